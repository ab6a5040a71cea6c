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


def view_3d(extent_mm: float = 3000.0, spacing_mm: float = 250.0, distance_mm: float = 4000.0):
    """A pyqtgraph.opengl view with a floor grid of `extent_mm` in squares of
    `spacing_mm`, seen from `distance_mm`; only where `qt.opengl_available()`."""
    import pyqtgraph.opengl as gl

    from app.gui.qt import QtGui

    view = gl.GLViewWidget()
    grid = gl.GLGridItem(size=QtGui.QVector3D(extent_mm, extent_mm, 1))
    grid.setSpacing(spacing_mm, spacing_mm, 1)
    view.addItem(grid)
    view.setCameraPosition(distance=distance_mm)
    return view
