# rotvis: make run (the application on the simulated rig), make demo (the whole batch
# pipeline on a simulated image set), make test (the whole suite, headless, and the
# manual built), make docs (the manual alone).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
DEMO := build/demo

.PHONY: run demo test lint benchmark translations installer docs screenshots clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# Installed (editable) when pyproject.toml changes, with both camera extras (their tests
# run on pylon's camera emulator and the genicam wheel's emulated devices) and the docs
# extra (make test builds the manual, so that it cannot rot). Without compiling every
# installed module first (--no-compile): Python compiles the ones it imports when it
# first does, and the install takes 19 s in place of 31.
$(VENV)/.installed: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet --no-compile -e '.[test,basler,genicam,docs]'
	touch $@

run: $(VENV)/.installed
	$(BIN)/rotvis gui --sim

demo: $(VENV)/.installed
	$(BIN)/rotvis simulate full -o $(DEMO) --seed 1
	$(BIN)/rotvis batch $(DEMO)/imageset.yaml -o $(DEMO)/calibration.yaml

# Python writes the bytecode of what it imports (__pycache__, ignored by git) even where
# the environment says not to (PYTHONDONTWRITEBYTECODE, set on some CI machines): else
# every test worker and every process a test starts compiles numpy, scipy, PySide6,
# OpenCV's and rotvis's modules from source again, 1.4 CPU s a process (on a clean clone
# the suite took 5 min 59 s so, and 4 min 55 s to 5 min 18 s writing it).
test: export PYTHONDONTWRITEBYTECODE =
test: $(VENV)/.installed
	$(BIN)/ruff check app core devices tests benchmarks docs
	$(BIN)/lint-imports
	$(BIN)/sphinx-build -W --keep-going -q -b html docs build/docs
	QT_QPA_PLATFORM=offscreen $(BIN)/python -m pytest -n auto --maxprocesses 4 --dist loadgroup --no-loadscope-reorder

benchmark: $(VENV)/.installed
	$(BIN)/python benchmarks/detection_speed.py

# The Chinese strings from app/gui/ (and its wizards/, and core's sentences listed in
# app/gui/core_texts.py) into the .ts (translations kept, those of texts
# gone dropped), then the .qm the application loads; both are committed.
TS := resources/translations/rotvis_zh_CN.ts
translations: $(VENV)/.installed
	$(BIN)/python -m app.gui.core_catalog
	$(BIN)/pyside6-lupdate app/gui/*.py app/gui/wizards/*.py -locations none -no-obsolete \
		-source-language en -target-language zh_CN -ts $(TS)
	$(BIN)/pyside6-lrelease $(TS) -qm $(TS:.ts=.qm)

# The application as one self-contained folder for the lab machines (installer/): PyInstaller
# (the `installer` extra) builds build/installer/rotvis/ and its archive, prints the size,
# then the bundle's smoke test runs it with an empty environment (needs xvfb-run).
$(VENV)/.installer: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[installer,basler,genicam]'
	touch $@

installer: $(VENV)/.installer
	$(BIN)/python installer/build.py

# The operator's manual (docs/, Sphinx with myst-parser and sphinx-argparse) into
# build/docs/, warnings as errors; it needs no display and no network.
docs: $(VENV)/.installed
	$(BIN)/sphinx-build -W --keep-going -b html docs build/docs

# The manual's screenshots, made by the application itself: every page of every wizard
# on the simulated rig, in English and in Chinese (a few minutes each; needs xvfb-run),
# then made small (docs/shrink_screenshots.py) into docs/_static/screenshots/.
SHOTS := docs/_static/screenshots
screenshots: $(VENV)/.installed
	rm -rf build/screenshots
	xvfb-run -a -s "-screen 0 1600x1200x24" $(BIN)/rotvis gui --sim --screenshot build/screenshots/en --every-page --language en
	xvfb-run -a -s "-screen 0 1600x1200x24" $(BIN)/rotvis gui --sim --screenshot build/screenshots/zh_CN --every-page --language zh_CN
	$(BIN)/python docs/shrink_screenshots.py build/screenshots $(SHOTS)

clean:
	rm -rf build $(VENV)
