"""PySide6 first, then pyqtgraph (it binds to the Qt already imported), configured once
for numpy/OpenCV images (row-major)."""

# isort: skip_file
from __future__ import annotations

from PySide6 import QtCore, QtGui, QtWidgets  # noqa: F401
import pyqtgraph

pyqtgraph.setConfigOptions(imageAxisOrder="row-major", antialias=True, background="w",
                           foreground="k")
