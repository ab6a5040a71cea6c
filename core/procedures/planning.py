"""Which sweep measures the optical-centre offset to the accuracy wanted (`rotvis plan`).

From the camera, the board, its distance, the corner noise, the turntable's reading
noise (it dominates short sweeps: 0.003 degrees per reading makes a ±4 degree sweep's
bound four times its noise-free one) and a guess of the offset, the Cramér–Rao bound
of the joint fit (core.procedures.offset) for each candidate sweep:
symmetric ranges ±R in steps S in every frame of which the camera sees the whole board
(a sweep that turns the board out of view takes frames that are lost). The plan is the
candidate with the fewest frames that reaches the accuracy (the smaller range among
equals). The geometry: the board where the camera sees it at reading 0 (its pose by PnP
from an image, where there is one) or else face-on on the optical axis at the distance
given; the pan axis pointing up (-y), the offset along the optical axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis, Pose
from core.geometry.targets import Target
from core.procedures.offset import cramer_rao_distance_std
from core.twin.rig import board_facing, sees

RANGES_DEG = (2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0, 30.0)
STEPS_DEG = (0.5, 1.0, 1.5, 2.0, 3.0)


@dataclass(frozen=True)
class SweepOption:
    range_deg: float  # the sweep is -range .. +range
    step_deg: float
    frames: int  # frames of the sweep, in each of which the whole board is seen
    distance_std_mm: float  # the bound, one sigma


@dataclass(frozen=True)
class SweepPlan:
    options: list[SweepOption]
    chosen: SweepOption | None  # None: no candidate reaches the accuracy
    accuracy_mm: float


def plan_offset_sweep(camera: CameraModel, target: Target, board_distance_mm: float,
                      noise_px: float, accuracy_mm: float, offset_mm: float = 50.0,
                      reading_noise_deg: float = 0.0,
                      board_in_camera: Pose | None = None) -> SweepPlan:
    """Evaluate the candidate sweeps; the bound for each, and the cheapest that suffices.
    `board_in_camera`: the board as the camera sees it now (x_camera = R x_board + t,
    mm), in place of one face-on at `board_distance_mm`."""
    axis = Axis([0.0, -1.0, 0.0], [0.0, 0.0, -offset_mm])
    board0 = board_in_camera or board_facing(target, [0.0, 0.0, board_distance_mm],
                                             [0.0, 0.0, 0.0])
    options = []
    for range_deg in RANGES_DEG:
        for step in STEPS_DEG:
            readings = np.arange(-range_deg, range_deg + step / 2, step)
            seen = [r for r in readings
                    if sees(camera, target, board0.then(axis.motion(r).inverse()))]
            if len(seen) < max(3, len(readings)):
                continue
            std = cramer_rao_distance_std(camera, target, axis, board0, np.array(seen),
                                          noise_px, reading_noise_deg)
            options.append(SweepOption(range_deg, step, len(seen), std))
    good = [o for o in options if o.distance_std_mm <= accuracy_mm]
    chosen = min(good, key=lambda o: (o.frames, o.range_deg)) if good else None
    return SweepPlan(options, chosen, accuracy_mm)
