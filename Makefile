# orienter: the two commands a newcomer needs are `make demo` and `make test`.
.DEFAULT_GOAL := help
VENV   := .venv
PY     := $(VENV)/bin/python
# Each run gets its own DDS domain and stays on this host (see test/conftest.py).
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST

.PHONY: help setup demo test bench clean

help:  ## list the targets
	@grep -E '^[a-z]+:.*##' $(MAKEFILE_LIST) | sed 's/:.*## /\t/'

setup:  ## create .venv, install pinned dependencies, build the interfaces (idempotent)
	@bash tools/setup.sh

demo: setup  ## run the whole cell on the default config (config/cell.yaml)
	$(VENV)/bin/orienter_cell --config config/cell.yaml

test: setup  ## run every test (unit, property, integration over DDS)
	$(PY) -m pytest

bench: setup  ## run the benchmarks; tables go to bench/results/
	@for b in bench/*.py; do echo "== $$b"; $(PY) $$b || exit 1; done

clean:  ## remove the build tree (keeps .venv)
	rm -rf build out .pytest_cache
