"""The calibration model: calibration.yaml as typed, immutable sections, each with its
provenance and validity (`document.Calibration`, `load_calibration`, `save_calibration`),
one module per section (cameras, rig, turntable, offset, localization). It is the only
code that knows the file's keys; it never imports the procedures.
"""
