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
class Noises:
    """The noises a plan is predicted with: the corners' (px, one sigma per coordinate)
    of every noise group, `by_group` where a group has its own ({group: px}, the
    adjustment's group names "intrinsics NAME KIND ROLE": `Observation.noise`), else
    `by_camera` where its camera has one ({"intrinsics NAME": px}); and the turntable
    readings' (deg)."""

    corner_px: float
    reading_deg: float
    by_group: dict[str, float] = field(default_factory=dict)
    by_camera: dict[str, float] = field(default_factory=dict)

    def of(self, group: str) -> float:
        if group in self.by_group:
            return self.by_group[group]
        return self.by_camera.get(" ".join(group.split()[:2]), self.corner_px)

    @classmethod
    def measured(cls, calibration: Calibration, corner_px: float, reading_deg: float
                 ) -> Noises:
        """The noises a calibration's joint adjustment estimated: each camera's by kind of
        target and role (`CameraIntrinsics.corner_noise_px`), the median of a camera's
        for its other groups, and the readings' (the turntable section's); `corner_px`
        for a camera it measured none of, and `reading_deg` where it has no turntable
        noise."""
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
        return cls(corner_px, measured or reading_deg, by_group, by_camera)
