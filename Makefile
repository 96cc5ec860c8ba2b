# orienter: the two commands a newcomer needs are `make demo` and `make test`;
# `make check` is the quick run while changing code.
.DEFAULT_GOAL := help
VENV   := .venv
PY     := $(VENV)/bin/python
# Each run gets its own DDS domain and stays on this host (see test/conftest.py).
export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST

.PHONY: help setup demo test check fuzz bench clean

help:  ## list the targets
	@grep -E '^[a-z]+:.*##' $(MAKEFILE_LIST) | sed 's/:.*## /\t/'

setup:  ## create .venv, install pinned dependencies, build the interfaces (idempotent)
	@bash tools/setup.sh

demo: setup  ## run the whole cell on the default config (config/cell.yaml)
	$(VENV)/bin/orienter_cell --config config/cell.yaml

# Two workers, a whole module each at a time (--dist loadfile), each on its own ROS domain.
TEST_WORKERS ?= 2

test: setup  ## run every test (unit, property, integration over DDS) in TEST_WORKERS processes; what CI runs
	$(PY) -m pytest -n $(TEST_WORKERS) --dist loadfile

check: setup  ## the quick tests: all but those marked ros or slow (see pytest.ini)
	$(PY) -m pytest -m "not ros and not slow"

# `make test` fuzzes every node with 300 requests in all; this is the long run (docs/fuzzing.md).
FUZZ_EXAMPLES ?= 5000

fuzz: setup  ## hostile-input fuzzing of every node over DDS, FUZZ_EXAMPLES (5000) requests
	ORIENTER_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest -m ros test/test_fuzz_nodes.py

# The benchmark scripts; bench/dds_latency.py (run by plan_orientation.py),
# bench/message_floor_server.py (a node it starts), bench/load_clients.py (the client
# processes of service_load.py) and bench/paired_test.py (the Wilcoxon signed-rank test of
# swarm_heuristics.py) are parts of them, not benchmarks of their own.
BENCHES := plan_orientation service_load gripper_sim recognition registration swarm swarm_heuristics curved_plans cell curved_gripper catalogue friction

bench: setup  ## run the benchmarks; tables go to bench/results/
	@for b in $(BENCHES); do echo "== bench/$$b.py"; $(PY) bench/$$b.py || exit 1; done

clean:  ## remove the build tree (keeps .venv)
	rm -rf build out .pytest_cache
