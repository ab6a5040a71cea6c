"""PySide6 first, then pyqtgraph (it binds to the Qt already imported), configured once
for numpy/OpenCV images (row-major)."""

# isort: skip_file
from __future__ import annotations

from PySide6 import QtCore, QtGui, QtWidgets  # noqa: F401
import pyqtgraph

pyqtgraph.setConfigOptions(imageAxisOrder="row-major", antialias=True, background="w",
                           foreground="k")
# each wizard's 3D view is a QOpenGLWidget in its own window: pyqtgraph's shaders,
# compiled once, work in every one only if their contexts share (set before the
# QApplication exists, which importing this module precedes)
QtCore.QCoreApplication.setAttribute(QtCore.Qt.AA_ShareOpenGLContexts)


def opengl_available() -> bool:
    """Whether this display can draw pyqtgraph's 3D views (remote desktops and some
    virtual machines cannot)."""
    app = QtWidgets.QApplication.instance()
    if app is None or app.platformName() in ("offscreen", "minimal", "vnc"):
        return False
    try:
        import pyqtgraph.opengl  # noqa: F401  (needs PyOpenGL)
        from PySide6.QtGui import QOffscreenSurface, QOpenGLContext
    except ImportError:
        return False
    context = QOpenGLContext()
    if not context.create():
        return False
    surface = QOffscreenSurface()
    surface.create()
    ok = context.makeCurrent(surface)
    context.doneCurrent()
    return bool(ok)
