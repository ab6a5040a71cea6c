"""How long the UI thread is kept from its events while the wizards work (issue goal:
never more than 100 ms): a 5 ms timer on the UI thread records the gaps between its
ticks while, on the simulated rig, the intrinsics wizard's live capture takes views and
calibrates, and the offset wizard plans, sweeps, fits and aligns. Prints the longest
gap and the 99th percentile for each, and where the longest happened.

Run: QT_QPA_PLATFORM=offscreen python benchmarks/ui_latency.py (or under xvfb-run).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from app.gui.launch import wait_until
from app.gui.main_window import MainWindow
from app.gui.qt import QtCore, QtWidgets


class GapMeter:
    """Gaps (s) between the ticks of a 5 ms timer on the UI thread, with what was going
    on at the time."""

    def __init__(self):
        self.gaps: list[tuple[float, str]] = []
        self.doing = ""
        self._last = time.perf_counter()
        self.timer = QtCore.QTimer()
        self.timer.setInterval(5)
        self.timer.timeout.connect(self._tick)
        self.timer.start()

    def _tick(self) -> None:
        now = time.perf_counter()
        self.gaps.append((now - self._last, self.doing))
        self._last = now

    def report(self, label: str) -> None:
        gaps = np.array([g for g, _ in self.gaps])
        worst = max(self.gaps)
        print(f"{label}: {len(gaps)} ticks, longest gap {worst[0] * 1000:.0f} ms (during "
              f"{worst[1]}), 99th percentile {np.percentile(gaps, 99) * 1000:.0f} ms")
        self.gaps.clear()


def main() -> None:
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication([])
    with tempfile.TemporaryDirectory() as scratch:
        settings = QtCore.QSettings(str(Path(scratch) / "s.ini"), QtCore.QSettings.IniFormat)
        settings.setValue("project", str(Path(scratch) / "project"))
        window = MainWindow(settings, simulated=True)
        window.show()
        meter = GapMeter()

        wizard = window.open_intrinsics()
        meter.doing = "the live view"
        wizard.next()
        live = wizard.page(1)
        wait_until(lambda: live.guide is not None and len(live.guide.views) >= 8, 300,
                   "eight live views")
        meter.doing = "the intrinsics calibration"
        wizard.next()
        wait_until(lambda: wizard.currentId() == 3, 300, "the calibration")
        meter.doing = "the results page"
        wizard.accept()
        meter.report("intrinsics (live capture, calibration, results)")

        wizard = window.open_offset()
        plan = wizard.page(0)
        planned = []
        plan.planned.connect(lambda: planned.append(True))
        meter.doing = "planning"
        plan.plan()
        wait_until(lambda: planned, 120, "the plan")
        meter.doing = "the sweep and the fit"
        wizard.next()
        wait_until(lambda: wizard.currentId() == 2, 300, "the sweep")
        meter.doing = "the alignment"
        result = wizard.page(2)
        result.align_button.click()
        wait_until(lambda: result.aligned is not None, 600, "the alignment")
        wizard.accept()
        meter.report("offset (plan, sweep, fit, alignment)")
        window.close()
        app.processEvents()


if __name__ == "__main__":
    main()
