"""Board poses a calibration operator would show a camera, for the digital twin.

A good calibration set tilts the board about varied axes (that is what makes the
focal length observable), shows it at a range of sizes, and brings its points into
every part of the image, corners and edges included (that is what makes the
distortion observable). `board_views` draws such a set at random, reproducibly.

Frames: poses map the board frame of `core.geometry.targets` to the camera frame (OpenCV:
x right, y down, z forward), x_cam = R @ x_board + t, lengths in mm; image positions
are pixels with the origin at the centre of the top-left pixel.
"""

from __future__ import annotations

import cv2
import numpy as np

from core.geometry.camera import CameraModel
from core.geometry.targets import Target

# In-plane rotation of the board (degrees, either way): operators hold it about upright,
# which also keeps the point order of symmetric grids unambiguous for OpenCV's detectors.
_MAX_ROLL_DEG = 15.0
# Margin of every point from the image border, as a fraction of the image width.
_MARGIN = 0.02
# Placement aims this many pixels further in than the margin, so that the final
# (strict) check has room for the placement's convergence tolerance.
_SLACK_PX = 1.0
# Where the board goes in the image, as the position of its bounding box in the free
# room left and right, above and below (0: at the margin, 1: at the opposite margin).
# Corners first, then edges, then the centre, so that even a few views cover the image.
_CORNERS = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
_EDGES = [(0.5, 0.0), (0.0, 0.5), (1.0, 0.5), (0.5, 1.0)]
_JITTER = 0.1
# Draws of a view's attitude and size before giving up on placing it.
_ATTEMPTS = 50
# Fixed-point steps of a placement (it converges in a handful).
_ITERATIONS = 100


def board_views(
    camera: CameraModel,
    target: Target,
    count: int,
    rng: np.random.Generator,
    *,
    max_tilt_deg: float = 40.0,
    fill: tuple[float, float] = (0.25, 0.6),
) -> list[tuple[np.ndarray, np.ndarray]]:
    """`count` board poses (R_board_in_camera (3, 3), t_board_in_camera_mm (3,)) for
    calibrating `camera`.

    Each view tilts the board away from facing the camera squarely (relative to the
    line of sight to the board's centre) by up to `max_tilt_deg` about an axis of
    random direction, rolls it by up to 15 degrees, and sets its distance so that the
    points' bounding box spans a fraction of the image width drawn from `fill` (less
    when the board would not fit otherwise). The views visit the image's corners,
    then its edges, then its centre, in random order and with jitter, so the set
    covers the image. Every point projects inside the image with a margin of 2 % of
    its width (and the dots of circle grids lie wholly inside it), and the printed
    face is towards the camera. Deterministic for a given state of `rng`.
    """
    if count < 0:
        raise ValueError(f"count must not be negative, got {count}")
    if not 0 < fill[0] <= fill[1] <= 1:
        raise ValueError(f"fill must be a range within (0, 1], got {fill}")
    if not 0 <= max_tilt_deg < 90:
        raise ValueError(f"max_tilt_deg must be in [0, 90), got {max_tilt_deg}")
    points = target.object_points()
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    local = points - centre
    place = _Placement(camera, local, _rims(target) - centre)
    views = []
    for anchor in _anchors(count, rng):
        for _ in range(_ATTEMPTS):  # a placement fails only for unlucky draws: draw again
            roll = np.radians(rng.uniform(-_MAX_ROLL_DEG, _MAX_ROLL_DEG))
            tilt = np.radians(max_tilt_deg) * np.sqrt(rng.uniform())  # ~uniform over the cap
            axis = rng.uniform(0, 2 * np.pi)
            turn = _rotation(tilt * np.array([np.cos(axis), np.sin(axis), 0.0]))
            attitude = turn @ _rotation([0.0, 0.0, roll])
            pose = place(attitude, rng.uniform(*fill), anchor)
            if pose is not None:
                break
        else:
            raise ValueError(f"cannot place the target in the {camera.image_size} image")
        R, position = pose
        views.append((R, position - R @ centre))
    return views


def _anchors(count: int, rng: np.random.Generator) -> list[np.ndarray]:
    """Bounding-box positions (fractions of the free room) for `count` views."""
    anchors: list[np.ndarray] = []
    while len(anchors) < count:
        for group in (_CORNERS, _EDGES, [(0.5, 0.5)]):
            for k in rng.permutation(len(group)):
                jitter = rng.uniform(-_JITTER, _JITTER, 2)
                anchors.append(np.clip(np.asarray(group[k]) + jitter, 0.0, 1.0))
    return anchors[:count]


def _rotation(rotvec) -> np.ndarray:
    return cv2.Rodrigues(np.asarray(rotvec, float).reshape(3, 1))[0]


class _Placement:
    """Places a board of given attitude so that its points fill and sit where asked.

    The board's centre is on the ray of ideal normalized direction (cx, cy, 1) at
    depth z; its attitude is given relative to that line of sight. Fixed-point
    iteration on (cx, cy, z) against the distorted projection of the points (kept a
    margin from the border) and of the rims of dots (kept inside the image, for a
    dot cut by the border is not found as a dot).
    """

    def __init__(self, camera: CameraModel, local: np.ndarray, rims: np.ndarray):
        self.camera = camera
        self.local = local
        self.rims = rims
        width, height = camera.image_size
        self.margin = _MARGIN * width
        self.room = np.array([width - 1, height - 1]) - 2 * _SLACK_PX
        # Widest ideal ray in the image: points beyond it would be mapped back inside by a
        # distortion polynomial that folds over, where no renderer would show them.
        border = np.concatenate([
            np.column_stack([np.linspace(-0.5, width - 0.5, 200), np.full(200, v)])
            for v in (-0.5, height - 0.5)
        ] + [
            np.column_stack([np.full(200, u), np.linspace(-0.5, height - 0.5, 200)])
            for u in (-0.5, width - 0.5)
        ])
        self.reach = np.linalg.norm(camera.normalized(border), axis=1).max()

    def __call__(self, attitude: np.ndarray, fill: float,
                 anchor: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """(R, position of the board's centre) or None if the placement fails."""
        k = self.camera.camera_matrix
        width = self.camera.image_size[0]
        cx, cy = self.camera.normalized((_SLACK_PX + self.room / 2)[None])[0]  # from the centre
        z = k[0, 0] * max(np.ptp(self.local[:, 0]), 1e-9) / (fill * width)
        for _ in range(_ITERATIONS):
            R, position = self._pose(attitude, cx, cy, z)
            projected = self._project(R, position)
            if projected is None:
                return None
            points, rims = projected
            lo, hi = points.min(axis=0) - self.margin, points.max(axis=0) + self.margin
            if len(rims):
                lo = np.minimum(lo, rims.min(axis=0) - _SLACK_PX)
                hi = np.maximum(hi, rims.max(axis=0) + _SLACK_PX)
            size = hi - lo  # of the box that must fit in the image, at the current scale
            scale = min(fill * width / np.ptp(points[:, 0]), *(self.room / size))
            wanted = _SLACK_PX + size * scale / 2 + anchor * (self.room - size * scale)
            shift = wanted - (lo + hi) / 2
            cx += shift[0] / k[0, 0]
            cy += shift[1] / k[1, 1]
            z /= scale
            if np.all(np.abs(shift) < 0.05) and abs(scale - 1) < 1e-4:
                break
        R, position = self._pose(attitude, cx, cy, z)
        return (R, position) if self._valid(R, position) else None

    def _pose(self, attitude: np.ndarray, cx: float, cy: float,
              z: float) -> tuple[np.ndarray, np.ndarray]:
        """Attitude relative to the line of sight turned into the camera frame."""
        sight = np.array([cx, cy, 1.0])
        direction = sight / np.linalg.norm(sight)
        axis = np.cross([0.0, 0.0, 1.0], direction)
        angle = np.arccos(np.clip(direction[2], -1.0, 1.0))
        turn = np.linalg.norm(axis)
        look = _rotation(axis / turn * angle) if turn > 0 else np.eye(3)
        return look @ attitude, z * sight

    def _project(self, R: np.ndarray,
                 position: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """Pixels of the points and of the rims, or None if any is not truly in view."""
        cam = np.vstack([self.local, self.rims]) @ R.T + position
        if np.any(cam[:, 2] <= 0):
            return None
        ideal = cam[:, :2] / cam[:, 2:]
        if np.linalg.norm(ideal, axis=1).max() > self.reach:
            return None
        uv = self.camera.project(cam)
        return uv[: len(self.local)], uv[len(self.local):]

    def _valid(self, R: np.ndarray, position: np.ndarray) -> bool:
        if R[:, 2] @ position <= 0:  # the printed face turned away from the camera
            return False
        projected = self._project(R, position)
        if projected is None:
            return False
        points, rims = projected
        width, height = self.camera.image_size
        far = np.array([width - 1.0, height - 1.0])
        return bool(np.all(points >= self.margin) and np.all(points <= far - self.margin)
                    and np.all(rims >= 0) and np.all(rims <= far))


def _rims(target: Target, per_dot: int = 16) -> np.ndarray:
    """Points (N, 3) on the outlines of a circle grid's dots (board frame, mm); else none."""
    if target.kind not in ("circles", "acircles"):
        return np.zeros((0, 3))
    angles = np.linspace(0, 2 * np.pi, per_dot, endpoint=False)
    ring = target.dot_diameter_mm / 2 * np.column_stack(
        [np.cos(angles), np.sin(angles), np.zeros(per_dot)])
    return (target.object_points()[:, None] + ring[None]).reshape(-1, 3)
