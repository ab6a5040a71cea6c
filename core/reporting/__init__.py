"""The calibration shown to people: the HTML report."""
