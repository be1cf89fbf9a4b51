# Set-up, the main job, the tests and the benchmarks. Every target installs what it
# needs into .venv first, so on a fresh machine `make run` and `make test` are enough.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: setup run reproduce test test-fast bench lint clean

setup: $(STAMP)

# the CPU build of torch goes in first: a torch pulled in unpinned is a CUDA build of several GB
$(STAMP): pyproject.toml tests/requirements/lerobot-nodeps.txt tests/requirements/lerobot-deps.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet torch==2.13.0
	$(PY) -m pip install --quiet -e ".[dev,ray]"
	$(PY) -m pip install --quiet --no-deps -r tests/requirements/lerobot-nodeps.txt
	$(PY) -m pip install --quiet -r tests/requirements/lerobot-deps.txt
	touch $(STAMP)

# the main job at the small embedded default scale
run: $(STAMP)
	$(VENV)/bin/tawbc-run

# the paper's experiments (Tables II and III) at the default reproduction scale
reproduce: $(STAMP)
	$(VENV)/bin/tawbc-reproduce --out runs/paper

# the whole suite, slow end-to-end tests included
test: $(STAMP)
	$(PY) -m pytest -n 2 tests

test-fast: $(STAMP)
	$(PY) -m pytest -n 2 -m "not slow" tests

bench: $(STAMP)
	$(PY) benchmarks/env_step.py
	$(PY) benchmarks/contact_model.py
	$(PY) benchmarks/height_query.py
	$(PY) benchmarks/experts.py
	$(PY) benchmarks/dataset_io.py
	$(PY) benchmarks/collect_workers.py
	$(PY) benchmarks/inference.py
	$(PY) benchmarks/distill_train.py
	$(PY) benchmarks/viz_replay.py

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
