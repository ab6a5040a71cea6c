# rotvis: make run (the simulated rig), make test (the whole suite, headless).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
DEMO := build/demo

.PHONY: run test lint benchmark clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# Installed (editable) when pyproject.toml changes.
$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

run: $(VENV)/.installed
	$(BIN)/rotvis simulate full -o $(DEMO) --seed 1
	$(BIN)/rotvis batch $(DEMO)/imageset.yaml -o $(DEMO)/calibration.yaml

test: $(VENV)/.installed
	$(BIN)/ruff check app core devices tests benchmarks
	$(BIN)/lint-imports
	QT_QPA_PLATFORM=offscreen $(BIN)/python -m pytest

benchmark: $(VENV)/.installed
	$(BIN)/python benchmarks/detection_speed.py

clean:
	rm -rf build $(VENV)
