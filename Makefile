# `make demo` and `make test` each create (or reuse) .venv in the checkout.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
OUT ?= out
# DDS stays on loopback; a fixed domain unless the caller chose one.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST
export ROS_DOMAIN_ID ?= 42

.PHONY: demo reproduce envelope test test-fast lint bench bench-graph clean

$(STAMP): requirements.txt setup.py setup.cfg package.xml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $(STAMP)

# The failure-reconfiguration demo through the node graph (MCAP + comparisons), then Race's blended stick.
demo: $(STAMP)
	$(BIN)/afti-fcs demo --out $(OUT)/demo
	$(BIN)/afti-fcs demo --stick --out $(OUT)/demo_stick

# All 56 thesis cases with the batch simulator: report.html + figures.
reproduce: $(STAMP)
	$(BIN)/afti-fcs reproduce --out $(OUT)/reproduce

# The reconfiguration envelope: a 4,704-run sweep on a local Dask cluster, then its report (out/envelope/).
envelope: $(STAMP)
	$(BIN)/afti-fcs sweep --spec config/sweeps/envelope.yaml --out $(OUT)/envelope
	$(BIN)/afti-fcs envelope-report $(OUT)/envelope

test: $(STAMP)
	$(BIN)/python -m pytest -q test

# Everything but the tests that start node processes (marked graph) or Dask clusters (marked cluster): about 3 minutes on 2 cores.
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not graph and not cluster" test

lint: $(STAMP)
	$(BIN)/ruff check . && $(BIN)/ruff format --check .

bench: $(STAMP)
	$(BIN)/python bench/bench_reproduce.py
	$(BIN)/python bench/bench_sweep.py

# 10 min of real time per executor, on the normal scheduler and with both cores hogged, then the lockstep speed (44 min in all here).
bench-graph: $(STAMP)
	$(BIN)/python bench/bench_graph.py

clean:
	rm -rf $(OUT) build install log
