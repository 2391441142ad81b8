# catenary-rt: the single entry point. `make demo` and `make test` work on a fresh machine.
PYTHON ?= python3
PIP := PIP_ROOT_USER_ACTION=ignore $(PYTHON) -m pip
CARGO ?= cargo

.PHONY: install demo test test-rust test-python bench bench-hil lint clean

# Pinned Python dependencies, then the package itself (maturin builds the Rust extension in release).
install:
	$(PIP) install --quiet -r requirements.lock
	$(PIP) install --quiet --no-build-isolation --no-deps -e .

demo: install
	$(PYTHON) -m catenary_rt.demo

test: install test-rust test-python

test-rust:
	$(CARGO) test --locked -p catenary-core -p catenary-hil

test-python:
	$(PYTHON) -m pytest -q

# Criterion micro-benchmarks, then the step-time study (production vs scipy, ~500 to ~1e5 DOF)
# that regenerates docs/benchmarks/step-time-study.md and step_time_vs_dof.png.
bench: install
	$(CARGO) bench --locked -p catenary-bench
	$(PYTHON) -m catenary_rt.bench.report

# The HiL latency study (about 12 minutes): 1, 5, 10 kHz, sleeping vs busy-polling, 60 s each;
# regenerates docs/benchmarks/hil-latency.md. Root switches real-time throttling off per case.
bench-hil: install
	$(PYTHON) tools/hil_latency.py --seconds 60 --out docs/benchmarks/hil-latency.md

lint:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --locked --workspace --all-targets -- -D warnings

clean:
	$(CARGO) clean
	rm -rf out .pytest_cache python/catenary_rt/*.so
