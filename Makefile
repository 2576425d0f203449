# Two commands on a fresh machine: `make run` then `make test`.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test bench clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/parakin report --output out/report

test: $(STAMP)
	$(PY) -m pytest src tests

# parakin parallelises over batches itself; BLAS threads inside small (6x6, 8x8) matrix
# kernels only contend with it on 2 cores (3-5x slower rigidity ranks measured), so one each.
bench: $(STAMP)
	OPENBLAS_NUM_THREADS=1 $(PY) benchmarks/run.py --output benchmarks/results.md

clean:
	rm -rf $(VENV) out .pytest_cache
