"""The desktop application (PySide6): a thin layer over `core` and `devices`.

Windows and wizard pages call the same functions as the command line; long work runs
on a `QThreadPool` through `app.gui.worker.JobWorker`, with progress and cancel.
Import PySide6 before pyqtgraph (STYLE.md 17): `app.gui.qt` does it once.
"""
