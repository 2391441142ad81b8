# catenary-rt: the single entry point. `make demo` and `make test` work on a fresh machine.
PYTHON ?= python3
PIP := PIP_ROOT_USER_ACTION=ignore $(PYTHON) -m pip
CARGO ?= cargo

.PHONY: install demo test test-rust test-python bench lint clean

# Pinned Python dependencies, then the package itself (maturin builds the Rust extension in release).
install:
	$(PIP) install --quiet -r requirements.lock
	$(PIP) install --quiet --no-build-isolation --no-deps -e .

demo: install
	$(PYTHON) -m catenary_rt.demo

test: install test-rust test-python

test-rust:
	$(CARGO) test --locked -p catenary-core

test-python:
	$(PYTHON) -m pytest -q

bench:
	$(CARGO) bench --locked -p catenary-bench

lint:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --locked --workspace --all-targets -- -D warnings

clean:
	$(CARGO) clean
	rm -rf out .pytest_cache python/catenary_rt/*.so
