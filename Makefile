# MEIOSIS Lab: `make lab` and `make test` set everything up from scratch on a machine with Python 3.11.
# make lab   the classroom set (environment.txt) and the kit, then JupyterLab on lab 00 in work/
# make test  adds the development set (environment-dev.txt, the kit editable), then ruff and mypy
#            (make check), then every test: on two workers, then the serial set alone
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
PIP    := $(BIN)/python -m pip install --no-compile --progress-bar on
# the files the installed (non-editable) kit is built from: a change reinstalls it for `make lab`
KIT    := $(shell find meiosis_lab models notebooks assignments -type f -not -path '*/__pycache__/*' \
                 -not -path '*/.ipynb_checkpoints/*' 2>/dev/null)

.PHONY: setup lab-setup check test lab bench demo clean

setup: $(VENV)/.dev
lab-setup: $(VENV)/.kit

$(VENV)/.lab: environment.txt
	@echo "== 1/2 the classroom set (environment.txt) into $(VENV)"
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(PIP) --upgrade pip
	$(PIP) -r environment.txt
	touch $@

# the kit itself, for the classroom: a plain install (the course's copy of the package); skipped
# where `make test` installed it editable
$(VENV)/.kit: $(VENV)/.lab pyproject.toml setup.py $(KIT)
	@echo "== 2/2 the kit (meiosis-lab)"
	if [ -f $(VENV)/.dev ]; then echo "the kit is installed editable (make test): nothing to do"; \
	else $(PIP) --no-deps --no-build-isolation . && rm -rf build; fi
	touch $@

$(VENV)/.dev: $(VENV)/.lab environment-dev.txt pyproject.toml setup.py
	@echo "== the development set (environment-dev.txt) and the kit, editable"
	$(PIP) -r environment-dev.txt
	$(PIP) --no-deps --no-build-isolation -e .
	@# an editable install skips the wheel's data files: the Jupyter settings of meiosis_lab/jupyter/
	install -D -m 644 meiosis_lab/jupyter/overrides.json $(VENV)/share/jupyter/lab/settings/overrides.json
	install -D -m 644 meiosis_lab/jupyter/meiosis_lab.json \
		$(VENV)/etc/jupyter/jupyter_server_config.d/meiosis_lab.json
	touch $@ $(VENV)/.kit

# lint, format and types (configured in pyproject.toml); `make test` runs them first
LINTED := meiosis_lab tests benchmarks
check: $(VENV)/.dev
	$(BIN)/ruff check $(LINTED)
	$(BIN)/ruff format --check $(LINTED)
	$(BIN)/mypy meiosis_lab

# ruff and mypy before the tests; then the tests on two workers, a file's items on one worker in
# order (a notebook's cells share its kernel), then alone the serial set (tests/conftest.py's SERIAL:
# browsers, hubs, servers, grading boxes with limits, the clock). Both run even if the first fails;
# make fails if either does.
test: check
test: $(VENV)/.dev
	status=0; \
	MUJOCO_GL=egl $(BIN)/python -m pytest tests notebooks $(wildcard assignments) $(wildcard instructor/answer_keys) --nbval-lax -p no:cacheprovider --durations=30 -n 2 --dist loadfile -m "not serial" || status=1; \
	MUJOCO_GL=egl $(BIN)/python -m pytest tests notebooks $(wildcard assignments) $(wildcard instructor/answer_keys) --nbval-lax -p no:cacheprovider --durations=30 -m serial || status=1; \
	exit $$status

lab: $(VENV)/.kit
	MUJOCO_GL=egl $(BIN)/python -m meiosis_lab lab --folder work

demo: $(VENV)/.kit
	MUJOCO_GL=egl $(BIN)/python -m meiosis_lab demo --out out/demo

bench: $(VENV)/.dev
	for script in benchmarks/*.py; do MUJOCO_GL=egl $(BIN)/python $$script || exit 1; done

clean:
	rm -rf $(VENV) build *.egg-info
