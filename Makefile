# catenary-rt: the single entry point. `make demo` and `make test` work on a fresh machine with
# Rust (cargo) and Python 3.11+ (with its venv module): they create the project's own virtual
# environment (.venv), install the hashed lock into it, build the Rust extension, and then only
# redo what changed. The system Python is never written to (PEP 668 distributions refuse that).
PYTHON ?= python3
CARGO ?= cargo
VENV := .venv
VPYTHON := $(VENV)/bin/python
PIP := PIP_DISABLE_PIP_VERSION_CHECK=1 $(VPYTHON) -m pip

# What the extension is built from: a change to any of these rebuilds it.
RUST_SOURCES := $(shell find crates -type f \( -name '*.rs' -o -name 'Cargo.toml' -o -name '*.toml' \) -not -path '*/target/*') Cargo.lock pyproject.toml

.PHONY: install demo test test-rust test-python bench bench-fmu bench-sweep bench-lines bench-ends bench-hil bench-flood lint wheel lock clean

# The FMU's binary (crates/catenary-fmu), packaged with catenary_rt for `catenary-rt export-fmu`.
FMU_BINARY := python/catenary_rt/_fmu/catenary_rt.so
CARGO_TARGET := $(or $(CARGO_TARGET_DIR),target)

install: $(VENV)/.built $(FMU_BINARY)

$(FMU_BINARY): $(RUST_SOURCES)
	$(CARGO) build --release --locked -p catenary-fmu
	mkdir -p $(dir $@)
	cp $(CARGO_TARGET)/release/libcatenary_fmu.so $@

$(VPYTHON):
	$(PYTHON) -m venv $(VENV)

# The pinned, hashed dependencies (runtime, build and test): a resolver wrote the lock.
$(VENV)/.dependencies: requirements.lock | $(VPYTHON)
	$(PIP) install --quiet --require-hashes --no-deps -r requirements.lock
	touch $@

# The package itself, editable: Python changes need no rebuild; maturin builds the extension.
# Its build backend calls the `maturin` command by name: the venv's bin must be on PATH (pip adds
# it only with build isolation).
$(VENV)/.built: $(VENV)/.dependencies $(RUST_SOURCES)
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(PIP) install --quiet --no-build-isolation --no-deps -e .
	touch $@

demo: install
	$(VPYTHON) -m catenary_rt.demo

test: install test-rust test-python

test-rust:
	$(CARGO) test --locked -p catenary-core -p catenary-hil -p catenary-capi -p catenary-fmu

test-python: install
	$(VPYTHON) -m pytest -q

# Criterion micro-benchmarks, then the step-time study (production vs scipy, ~500 to ~1e5 DOF)
# that regenerates docs/benchmarks/step-time-study.md and step_time_vs_dof.png.
bench: install
	$(CARGO) bench --locked -p catenary-bench
	$(VPYTHON) tools/step_time_report.py
	$(MAKE) bench-fmu bench-sweep bench-lines bench-ends

# The FMU's doStep from C against the C API and the native step (docs/benchmarks/fmu-step-time.md).
bench-fmu: install
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(VPYTHON) tools/fmu_step_time.py --repeats 7 --periods 20000 --out docs/benchmarks/fmu-step-time.md

# The built-in lines' moving-frame step, interleaved rounds (docs/benchmarks/line-step-time.md).
bench-lines: install
	$(VPYTHON) tools/line_step_time.py --out docs/benchmarks/line-step-time.md

# The moving frame's domain ends: accuracy and step time side by side (docs/benchmarks/domain-ends.md).
bench-ends: install
	$(VPYTHON) tools/domain_ends_study.py --out docs/benchmarks/domain-ends.md

# A 16-point study with 1 and 2 local Dask workers (docs/benchmarks/sweep-scaling.md).
bench-sweep: install
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(VPYTHON) tools/sweep_scaling.py --out docs/benchmarks/sweep-scaling.md

# The HiL server under 100 000 foreign datagrams a second, foreign frames read or dropped in the
# kernel (docs/benchmarks/hil-flood.md; about 2 minutes).
bench-flood: install
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(VPYTHON) tools/hil_flood.py --seconds 10 --out docs/benchmarks/hil-flood.md

# The HiL latency study (about 12 minutes): 1, 5, 10 kHz, sleeping vs busy-polling, 60 s each;
# regenerates docs/benchmarks/hil-latency.md. Root switches real-time throttling off per case.
bench-hil: install
	$(VPYTHON) tools/hil_latency.py --seconds 60 --out docs/benchmarks/hil-latency.md

# An abi3 wheel (CPython 3.11+) in dist/: installs with pip where no Rust toolchain is.
wheel: $(VENV)/.dependencies $(FMU_BINARY)
	$(VPYTHON) -m maturin build --release --locked --out dist

# Re-resolve the lock after changing pyproject.toml or requirements.in (needs uv in the venv).
lock: | $(VPYTHON)
	$(PIP) install --quiet uv
	$(VENV)/bin/uv pip compile pyproject.toml requirements.in --extra test --generate-hashes --universal \
		--python-version 3.11 -o requirements.lock

lint:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --locked --workspace --all-targets -- -D warnings

clean:
	$(CARGO) clean
	rm -rf out .pytest_cache python/catenary_rt/*.so $(FMU_BINARY) $(VENV) dist
