# MEIOSIS Lab: `make test` and `make lab` set everything up from scratch on a machine with Python.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: setup test lab bench demo clean

setup: $(STAMP)

$(STAMP): environment.txt pyproject.toml setup.py
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(STAMP)

test: $(STAMP)
	MUJOCO_GL=egl $(BIN)/python -m pytest tests notebooks $(wildcard assignments) $(wildcard instructor/answer_keys) --nbval-lax -p no:cacheprovider

lab: $(STAMP)
	MUJOCO_GL=egl $(BIN)/jupyter lab --notebook-dir=notebooks $$([ "$$(id -u)" = 0 ] && echo --allow-root)

demo: $(STAMP)
	MUJOCO_GL=egl $(BIN)/python -m meiosis_lab demo --out out/demo

bench: $(STAMP)
	for script in benchmarks/*.py; do MUJOCO_GL=egl $(BIN)/python $$script || exit 1; done

clean:
	rm -rf $(VENV) build *.egg-info
