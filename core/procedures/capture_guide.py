"""Guiding a live intrinsics capture: which parts of the image the views taken so far
cover, where the operator should hold the board next, and whether the board now in
view is a new pose, held still, worth taking (automatic capture).

Why: Zhang's method needs the points to reach every part of the image (distortion)
and the board tilted about varied axes (focal length). An operator cannot see the
first and forgets the second; the guide says both in words.

Points are pixels in the full image (origin at the centre of the top-left pixel), as
`core.detection.points.detect_live` gives them; the board's corner points are the four
extreme points of its grid (first and last of the first and last rows).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core.procedures.intrinsics import Coverage, coverage

GRID = (8, 6)  # coverage cells across, down (as IntrinsicsOptions.coverage_grid)
# A pose is new when its points moved on average more than this fraction of the image
# width from every view taken, or its perspective changed by more than NEW_TILT.
NEW_POSE_FRACTION = 0.06
NEW_TILT = 0.3
# Held still: the points moved on average less than this between two live frames (px).
STEADY_PX = 2.0
# A view is tilted when its `perspective` passes this: about 12 degrees with a lens
# whose focal length is the image width, 24 degrees with one of twice that.
TILTED = 0.2
VIEWS_WANTED = 15
# The image's nine regions, as (column third, row third), and what to tell the operator.
REGIONS = {(0, 0): "top left", (1, 0): "top", (2, 0): "top right",
           (0, 1): "left", (1, 1): "centre", (2, 1): "right",
           (0, 2): "bottom left", (1, 2): "bottom", (2, 2): "bottom right"}
TILTS = ("left", "right", "up", "down")  # which edge of the board to turn away


def perspective(points: np.ndarray, pattern_size: tuple[int, int],
                image_width_px: float) -> np.ndarray:
    """(horizontal, vertical) perspective of a full grid of points (cols x rows, row by
    row): the log of the ratio of the right edge's length to the left's (of the bottom
    edge's to the top's) over the board's apparent width (height) as a fraction of the
    image width. About sin(tilt) * image width / focal length whatever the board's size
    and distance; 0 facing the camera, positive when the right (bottom) side is nearer."""
    cols, rows = pattern_size
    grid = points.reshape(rows, cols, 2)
    left, right = (np.linalg.norm(grid[-1, c] - grid[0, c]) for c in (0, -1))
    top, bottom = (np.linalg.norm(grid[r, -1] - grid[r, 0]) for r in (0, -1))
    return np.array([np.log(right / left) / ((top + bottom) / 2 / image_width_px),
                     np.log(bottom / top) / ((left + right) / 2 / image_width_px)])


def tilt_direction(points: np.ndarray, pattern_size: tuple[int, int],
                   image_width_px: float) -> str | None:
    """Which way a view's board is turned away ("left", "right", "up", "down"), or None
    for a board about square to the camera."""
    horizontal, vertical = perspective(points, pattern_size, image_width_px)
    if max(abs(horizontal), abs(vertical)) < TILTED:
        return None
    if abs(horizontal) >= abs(vertical):
        return "left" if horizontal > 0 else "right"  # right edge nearer: left turned away
    return "up" if vertical > 0 else "down"


@dataclass(frozen=True)
class Hint:
    """Where to hold the board next: `kind` region (`detail` one of REGIONS' names),
    tilt (one of TILTS), more (how many views), or enough; the application words it in
    the operator's language."""

    kind: str
    detail: str


@dataclass
class CaptureGuide:
    """The views taken so far (each a full grid of points) before one camera."""

    image_size: tuple[int, int]  # (width, height) px
    pattern_size: tuple[int, int]  # OpenCV's (points per row, rows)
    views: list[np.ndarray] = field(default_factory=list)

    def add(self, points: np.ndarray) -> None:
        self.views.append(np.asarray(points, float))

    def remove(self, index: int) -> None:
        del self.views[index]

    def coverage(self) -> Coverage:
        return coverage(self.views, self.image_size, GRID)

    def tilts(self) -> set[str]:
        """The directions the views so far tilt the board."""
        return {d for d in (tilt_direction(v, self.pattern_size, self.image_size[0])
                            for v in self.views) if d}

    def empty_regions(self) -> list[str]:
        """The image's ninths that no view's points reach, worst (emptiest) first."""
        counts = self.coverage().counts
        rows, cols = counts.shape
        empty = []
        for (i, j), name in REGIONS.items():
            block = counts[j * rows // 3:(j + 1) * rows // 3, i * cols // 3:(i + 1) * cols // 3]
            filled = np.count_nonzero(block) / block.size
            if filled < 0.5:
                empty.append((filled, name))
        return [name for _, name in sorted(empty)]

    def hint(self) -> Hint:
        """What to do next."""
        empty = self.empty_regions()
        if empty:
            return Hint("region", empty[0])
        missing = [d for d in TILTS if d not in self.tilts()]
        if missing:
            return Hint("tilt", missing[0])
        if len(self.views) < VIEWS_WANTED:
            return Hint("more", str(VIEWS_WANTED - len(self.views)))
        return Hint("enough", "")

    def is_new_pose(self, points: np.ndarray) -> bool:
        """Whether a view of `points` differs enough from every view taken."""
        limit = NEW_POSE_FRACTION * self.image_size[0]
        tilt = perspective(points, self.pattern_size, self.image_size[0])
        for view in self.views:
            moved = np.mean(np.linalg.norm(points - view, axis=1))
            turned = np.max(np.abs(tilt - perspective(view, self.pattern_size,
                                                      self.image_size[0])))
            if moved < limit and turned < NEW_TILT:
                return False
        return True


def is_steady(points: np.ndarray, previous: np.ndarray | None) -> bool:
    """Whether the board stood still between two live frames (same points, px)."""
    return (previous is not None and previous.shape == points.shape
            and float(np.mean(np.linalg.norm(points - previous, axis=1))) < STEADY_PX)
