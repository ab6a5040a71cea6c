"""Small widgets the wizards share."""

from __future__ import annotations

from app.gui.qt import QtWidgets


def number_box(value: float, low: float, high: float, step: float,
               decimals: int = 1) -> QtWidgets.QDoubleSpinBox:
    """A spin box for a number in [low, high], starting at `value`."""
    box = QtWidgets.QDoubleSpinBox()
    box.setRange(low, high)
    box.setSingleStep(step)
    box.setDecimals(decimals)
    box.setValue(value)
    return box
