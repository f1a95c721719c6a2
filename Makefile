# Everything installs from nothing: `make run` and `make test` on a fresh clone.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
VILLA  := $(VENV)/bin/villa
STAMP  := $(VENV)/.installed

.PHONY: setup run test test-fast lint bench clean

$(STAMP): pyproject.toml
	@echo "villa: creating $(VENV) and installing villa with its dependencies (first run only, about a minute)"
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

run: $(STAMP)
	$(VILLA) validate
	$(VILLA) simulate formation default --games 4 --minutes 3 --jobs 2 --picture out/ball_heat.png
	$(VILLA) simulate formation default --static --out out/formation.png

test: $(STAMP) lint
	$(PY) -m pytest -q

test-fast: $(STAMP)
	$(PY) -m pytest -q -m "not slow"

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

bench: $(STAMP)
	$(PY) benchmarks/bench_config.py
	$(PY) benchmarks/bench_kinematics.py
	$(PY) benchmarks/bench_strategy.py
	$(PY) benchmarks/bench_kick_choice.py
	$(PY) benchmarks/bench_vision.py
	$(PY) benchmarks/bench_ball_scenes.py
	$(PY) benchmarks/bench_sim.py
	$(PY) benchmarks/bench_render.py
	$(PY) benchmarks/bench_sim_vision.py
	$(PY) benchmarks/bench_sweep.py

clean:
	rm -rf $(VENV) build *.egg-info
