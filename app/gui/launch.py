"""`rotvis gui`: start the application, or save screenshots of it and exit."""

from __future__ import annotations

import sys
from pathlib import Path


def run_gui(screenshot_dir: str | None = None, simulated: bool = False) -> int:
    """The application, on the configured hardware or (`simulated`, or none configured)
    on the simulated rig."""
    from app.gui.main_window import MainWindow
    from app.gui.qt import QtWidgets

    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication(sys.argv[:1])
    window = MainWindow(simulated=simulated or screenshot_dir is not None)
    window.show()
    if screenshot_dir is None:
        return app.exec()
    folder = Path(screenshot_dir)
    folder.mkdir(parents=True, exist_ok=True)
    save_screenshots(window, folder)
    window.close()
    return 0


def save_screenshots(window, folder: Path) -> list[Path]:
    """PNGs of the main window and of each wizard's first page."""
    from app.gui.qt import QtWidgets

    app = QtWidgets.QApplication.instance()
    app.processEvents()
    written = [folder / "main_window.png"]
    window.grab().save(str(written[0]))
    for name, open_wizard in (("intrinsics_wizard", window.open_intrinsics),
                              ("axes_wizard", window.open_axes),
                              ("offset_wizard", window.open_offset),
                              ("localize_wizard", window.open_localize)):
        wizard = open_wizard()
        app.processEvents()
        written.append(folder / f"{name}.png")
        wizard.grab().save(str(written[-1]))
        wizard.reject()
    return written
