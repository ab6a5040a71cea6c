"""A camera's live view with the detected target drawn over it.

`LiveFeed` grabs and detects on its own thread (`core.detection.points.detect_live`, a few
milliseconds at 1.3 megapixels) and hands the UI thread only the newest frame: while
the view is still drawing one, newer frames replace it rather than queue up, so a slow
display lowers the frame rate but never the responsiveness. `LiveView` draws the image
(a camera of 10 to 16 bits' in 8 bits: core.detection.depth.display_copy; the frame at
its depth stays `frame`), the points, and optionally a coverage map over it (cells no
view has reached yet).
"""

from __future__ import annotations

import logging
import threading
import time
import traceback

import numpy as np

from app.gui.i18n import error_sentence
from app.gui.qt import QtCore, QtWidgets, pyqtgraph
from core.detection.depth import display_copy
from core.errors import RotvisError

LOG = logging.getLogger("rotvis.gui")


class LiveFeed(QtCore.QThread):
    """Grab, detect, offer the newest frame; until `stop()`, or a grab fails."""

    frame_ready = QtCore.Signal()  # take it with `latest()`
    failed = QtCore.Signal(str)

    def __init__(self, camera, target):
        super().__init__()
        self.camera, self.target = camera, target
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._latest: tuple[np.ndarray, np.ndarray | None, float] | None = None

    def stop(self) -> None:
        self._stop.set()
        self.wait(3000)

    def latest(self) -> tuple[np.ndarray, np.ndarray | None, float] | None:
        """(image, points (N, 2) px or None, detection time s) of the newest frame, once."""
        with self._lock:
            latest, self._latest = self._latest, None
        return latest

    def run(self) -> None:
        from core.detection.points import NotFound, detect_live

        while not self._stop.is_set():
            try:
                image = self.camera.grab().image
                started = time.perf_counter()
                try:
                    points, _ = detect_live(image, self.target)
                except NotFound:
                    points = None
                spent = time.perf_counter() - started
            except RotvisError as exc:
                self.failed.emit(error_sentence(exc))
                return
            except Exception as exc:  # a defect: one sentence on screen, the trace logged
                LOG.error("live view:\n%s", traceback.format_exc())
                self.failed.emit(self.tr("The live view stopped ({error}); the log has the "
                                         "details.").format(error=exc))
                return
            with self._lock:
                fresh = self._latest is None
                self._latest = (image, points, spent)
            if fresh:  # otherwise the view has a signal pending and will take this one
                self.frame_ready.emit()


class LiveView(QtWidgets.QWidget):
    """The image, the detected points (green) and the uncovered cells (shaded)."""

    drawn = QtCore.Signal(object)  # the points of the frame just drawn, or None

    def __init__(self):
        super().__init__()
        self.canvas = pyqtgraph.GraphicsLayoutWidget()
        self.box = self.canvas.addViewBox(lockAspect=True, invertY=True, enableMouse=False)
        self.image = pyqtgraph.ImageItem(levels=(0, 255))
        self.shade = pyqtgraph.ImageItem()
        self.shade.setOpacity(0.35)
        self.points = pyqtgraph.ScatterPlotItem(size=7, pen=pyqtgraph.mkPen("#00c040", width=2),
                                                brush=None)
        for item in (self.image, self.shade, self.points):
            self.box.addItem(item)
        self.rate = QtWidgets.QLabel()
        layout = QtWidgets.QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.canvas, 1)
        layout.addWidget(self.rate)
        self.feed: LiveFeed | None = None
        self.frame: np.ndarray | None = None  # the frame drawn, at its depth (uint8, uint16)
        self._times: list[float] = []
        self.longest_draw_s = 0.0

    def start(self, camera, target, on_failure) -> None:
        self.stop()
        self.feed = LiveFeed(camera, target)
        self.feed.frame_ready.connect(self._draw)
        self.feed.failed.connect(on_failure)
        self._times.clear()
        self.feed.start()

    def stop(self) -> None:
        if self.feed is not None:
            self.feed.stop()
            self.feed = None

    @property
    def frames_per_second(self) -> float:
        """Frames drawn per second over the last two seconds."""
        recent = [t for t in self._times if t > time.monotonic() - 2.0]
        if len(recent) < 2:
            return 0.0
        return (len(recent) - 1) / (recent[-1] - recent[0])

    def show_coverage(self, counts: np.ndarray | None, image_size: tuple[int, int]) -> None:
        """Shade the cells of a coverage grid (rows, cols) that hold no point yet."""
        if counts is None:
            self.shade.clear()
            return
        empty = (counts == 0).astype(np.uint8)
        rgba = np.zeros(empty.shape + (4,), np.uint8)
        rgba[..., 0], rgba[..., 3] = 230, empty * 255
        self.shade.setImage(rgba)
        width, height = image_size
        self.shade.setRect(QtCore.QRectF(-0.5, -0.5, width, height))

    def _draw(self) -> None:
        latest = self.feed.latest() if self.feed is not None else None
        if latest is None:
            return
        started = time.perf_counter()
        image, points, detect_s = latest
        self.frame = image
        self.image.setImage(display_copy(image), autoLevels=False, levels=(0, 255))
        if points is None:
            self.points.clear()
        else:
            self.points.setData(points[:, 0], points[:, 1])
        now = time.monotonic()
        self._times = [t for t in self._times if t > now - 2.0] + [now]
        self.rate.setText(self.tr("{fps:.0f} frames a second; detection {ms:.0f} ms; {found}")
                          .format(fps=self.frames_per_second, ms=detect_s * 1000,
                                  found=self.tr("target found") if points is not None
                                  else self.tr("no target in view")))
        self.longest_draw_s = max(self.longest_draw_s, time.perf_counter() - started)
        self.drawn.emit(points)
