"""The calibration model: calibration.yaml read, merged and written."""
