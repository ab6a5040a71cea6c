"""The noises a plan is predicted with: each camera's corners', by target and role, and the
turntable readings'; measured by a calibration, or the twin's or a lab's typical ones."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core.calibration.document import Calibration

TWIN_CORNER_NOISE_PX = 0.005  # per coordinate: what the joint adjustment estimates on the
# twin's renders at its default blur and noise (docs/validation.md, the planning section)
TYPICAL_CORNER_NOISE_PX, TYPICAL_READING_NOISE_DEG = 0.29, 0.003  # a lab's camera and
# turntable, where nothing measured them


@dataclass(frozen=True)
class SizeLaw:
    """How a kind of target's points grow noisier as its image shrinks: a view whose
    neighbouring points are p px apart (`view_pitch_px`) has corners whose noise is
    proportional to min(p, knee_px) ** -exponent (a detector's windows and a dot's edge
    scale with the image of the pattern until they reach their largest size)."""

    exponent: float
    knee_px: float

    def relative(self, pitch_px: float) -> float:
        return float(min(pitch_px, self.knee_px) ** -self.exponent)


# measured on the twin's renders at its default blur and noise (the `full` scenario's 252
# views, per-view RMS residual of the joint adjustment against the view's pitch, each
# noise group's level its own; docs/validation.md, the planning section): a chessboard's
# corners at 19 px apart 1.5 times as noisy as at 33 px and more; a circle grid's dots at
# 19 px 2.0 times as noisy as at 30 px and more
TWIN_SIZE_LAWS = {"chessboard": SizeLaw(0.65, 33.0), "circles": SizeLaw(1.55, 30.0)}


def view_pitch_px(points_px: np.ndarray) -> float:
    """How far apart a view's neighbouring points are in its image (px): the median over
    its points (N, 2) of the distance to the nearest other."""
    gaps = np.linalg.norm(points_px[:, None] - points_px[None], axis=2)
    np.fill_diagonal(gaps, np.inf)
    return float(np.median(gaps.min(axis=1)))


@dataclass(frozen=True)
class Noises:
    """The noises a plan is predicted with: the corners' (px, one sigma per coordinate)
    of every noise group, `by_group` where a group has its own ({group: px}, the
    adjustment's group names "intrinsics NAME KIND ROLE": `Observation.noise`), else
    `by_camera` where its camera has one ({"intrinsics NAME": px}); and the turntable
    readings' (deg). `size_laws`: by kind of target, how a view's corners are noisier
    than its group's as its image is smaller (`SizeLaw`); a group's noise is then their
    mean square over its views. None: every view of a group alike."""

    corner_px: float
    reading_deg: float
    by_group: dict[str, float] = field(default_factory=dict)
    by_camera: dict[str, float] = field(default_factory=dict)
    size_laws: dict[str, SizeLaw] = field(default_factory=dict)

    def of(self, group: str) -> float:
        if group in self.by_group:
            return self.by_group[group]
        return self.by_camera.get(" ".join(group.split()[:2]), self.corner_px)

    def view_variances(self, groups: list[str], points_px: list[np.ndarray]) -> np.ndarray:
        """Each view's corner variance over its group's (`groups`: the noise groups of
        the views, "intrinsics NAME KIND ROLE"; `points_px`: their points), such that
        its group's mean over its corners is 1: all 1 without a size law for its kind."""
        relative = np.ones(len(groups))
        for index, (group, points) in enumerate(zip(groups, points_px, strict=True)):
            words = group.split()
            law = self.size_laws.get(words[2]) if len(words) > 2 else None
            if law is not None and len(points) > 1:
                relative[index] = law.relative(view_pitch_px(points)) ** 2
        counts = np.array([len(points) for points in points_px], float)
        for group in set(groups):
            mine = np.array([g == group for g in groups])
            relative[mine] /= np.sum(relative[mine] * counts[mine]) / np.sum(counts[mine])
        return relative

    @classmethod
    def measured(cls, calibration: Calibration, corner_px: float, reading_deg: float,
                 on_the_twin: bool = False) -> Noises:
        """The noises a calibration's joint adjustment estimated: each camera's by kind of
        target and role (`CameraIntrinsics.corner_noise_px`), the median of a camera's
        for its other groups, and the readings' (the turntable section's); `corner_px`
        for a camera it measured none of, and `reading_deg` where it has no turntable
        noise. `on_the_twin`: the plan's images will be the twin's renders, whose
        corners grow noisier with their image's size as `TWIN_SIZE_LAWS` say (a lab's
        camera's law is not known: its views are taken alike)."""
        from core.procedures.adjustment.assembly import intrinsics_key

        by_group, by_camera = {}, {}
        for name, camera in calibration.cameras.items():
            for group, value in camera.corner_noise_px.items():
                by_group[f"{intrinsics_key(name)} {group}"] = value
            if camera.corner_noise_px:
                by_camera[intrinsics_key(name)] = float(np.median(list(
                    camera.corner_noise_px.values())))
        table = calibration.turntable
        measured = table.reading_noise_deg if table is not None else None
        return cls(corner_px, measured or reading_deg, by_group, by_camera,
                   TWIN_SIZE_LAWS if on_the_twin else {})
