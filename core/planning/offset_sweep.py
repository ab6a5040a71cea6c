"""Which sweep measures the optical-centre offset to the accuracy wanted (`rotvis plan`).

From the camera, the board and its pose, the corner noise, the turntable's reading
noise (it dominates short sweeps: 0.003 degrees per reading makes a ±4 degree sweep's
bound four times its noise-free one) and a guess of the offset, the Cramér–Rao bound
of the joint fit (core.procedures.offset) for each candidate sweep:
symmetric ranges ±R in steps S in every frame of which the camera sees the whole board
(a sweep that turns the board out of view takes frames that are lost). The plan is the
candidate with the fewest frames that reaches the accuracy (the smaller range among
equals). The geometry: the board where the camera sees it in the sweep's middle frame
(its pose by PnP from an image taken there: the offset wizard's), or face-on on the
optical axis at the distance given (`rotvis plan offset`); the pan axis pointing up (-y),
the offset along the optical axis.

The bound is that of the fit the sweep will get: a sweep of fewer than
SHOTS_TO_ESTIMATE_READING_NOISE frames is fitted with the readings weighed at
FIRST_READING_NOISE_DEG (too few frames to estimate their noise), and is planned so;
planned with readings taken as nearly exact, a three-frame sweep was promised
0.033 mm and measured 80.4 ± 1.4 mm (true 82.02).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis, Pose
from core.geometry.targets import Target
from core.procedures.noise import FIRST_READING_NOISE_DEG, SHOTS_TO_ESTIMATE_READING_NOISE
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


def face_on(target: Target, distance_mm: float) -> Pose:
    """The board face-on on the optical axis at `distance_mm` (x_camera = R x_board + t,
    mm): the geometry `rotvis plan offset` is told."""
    return board_facing(target, [0.0, 0.0, distance_mm], [0.0, 0.0, 0.0])


def plan_offset_sweep(camera: CameraModel, target: Target, board_in_camera: Pose,
                      noise_px: float, accuracy_mm: float, offset_mm: float = 50.0,
                      reading_noise_deg: float = 0.0) -> SweepPlan:
    """Evaluate the candidate sweeps; the bound for each, and the cheapest that suffices.
    `board_in_camera`: the board as the camera sees it in the sweep's middle frame
    (x_camera = R x_board + t, mm; PnP of an image taken there, or `face_on`);
    `reading_noise_deg`: the turntable's (deg, one sigma), raised to the fit's
    FIRST_READING_NOISE_DEG for a sweep too short to estimate it."""
    axis = Axis([0.0, -1.0, 0.0], [0.0, 0.0, -offset_mm])
    options = []
    for range_deg in RANGES_DEG:
        for step in STEPS_DEG:
            readings = np.arange(-range_deg, range_deg + step / 2, step)
            seen = [r for r in readings
                    if sees(camera, target, board_in_camera.then(axis.motion(r).inverse()))]
            if len(seen) < max(3, len(readings)):
                continue
            weighed = (reading_noise_deg if len(seen) >= SHOTS_TO_ESTIMATE_READING_NOISE
                       else max(reading_noise_deg, FIRST_READING_NOISE_DEG))
            std = cramer_rao_distance_std(camera, target, axis, board_in_camera, np.array(seen),
                                          noise_px, weighed)
            options.append(SweepOption(range_deg, step, len(seen), std))
    good = [o for o in options if o.distance_std_mm <= accuracy_mm]
    chosen = min(good, key=lambda o: (o.frames, o.range_deg)) if good else None
    return SweepPlan(options, chosen, accuracy_mm)
