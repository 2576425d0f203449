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

bench: $(STAMP)
	$(PY) benchmarks/run.py --output benchmarks/results.md

clean:
	rm -rf $(VENV) out .pytest_cache
