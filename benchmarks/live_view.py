"""The live view's frame rate at 1.3 megapixels with detection drawn, and the longest
time the UI thread spends drawing one frame (issue goals: 10 frames a second or more,
never blocking the UI thread for 100 ms).

Two sources: a camera delivering ready 1280 x 1024 frames as fast as asked (the board
in 20 poses, rendered once by the twin, as a fast industrial camera would deliver
them), and the twin's simulated hand-held board, which renders every frame (what the
application shows on the simulated rig; rendering is most of its cost).

Run: QT_QPA_PLATFORM=offscreen python benchmarks/live_view.py
"""

from __future__ import annotations

import time

import numpy as np

from app.gui.live_view import LiveView
from app.gui.qt import QtWidgets
from core.acquisition.capture import Grab
from devices.cameras.twin import TwinHandheldCamera

SECONDS = 6.0


class ReadyFrames:
    """Frames already in memory, handed out in a loop."""

    name = "ready frames"

    def __init__(self, images: list[np.ndarray]):
        self.images, self.next = images, 0

    def grab(self) -> Grab:
        self.next += 1
        return Grab(self.images[self.next % len(self.images)], time.time())


def measure(app, camera, target, label: str) -> None:
    view = LiveView()
    view.resize(900, 720)
    view.show()
    drawn = []
    view.drawn.connect(lambda points: drawn.append(points is not None))
    view.start(camera, target, print)
    started = time.monotonic()
    while time.monotonic() - started < SECONDS:
        app.processEvents()
        time.sleep(0.001)
    seconds = time.monotonic() - started
    view.stop()
    app.processEvents()
    image = view.image.image
    print(f"{label}: {image.shape[1]} x {image.shape[0]} px, {len(drawn) / seconds:.1f} "
          f"frames a second drawn, target found in {sum(drawn)} of {len(drawn)}, longest "
          f"draw on the UI thread {view.longest_draw_s * 1000:.1f} ms")


def main() -> None:
    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication([])
    held = TwinHandheldCamera("aux1", "board", hold_frames=1, move_frames=0)
    frames = [held.grab().image for _ in range(20)]
    measure(app, ReadyFrames(frames), held.target, "ready frames (fast camera)")
    held = TwinHandheldCamera("aux1", "board")
    measure(app, held, held.target, "simulated hand-held board (renders each frame)")


if __name__ == "__main__":
    main()
