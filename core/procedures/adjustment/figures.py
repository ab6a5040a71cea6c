"""The figures a calibration reports, read from the joint adjustment's solution with
their covariance by propagation (`covariance.propagated`): each camera's intrinsics, a
camera's pose, an axis in the world or in the main camera's frame, the tilt axis's skew
and miss, the offset of the optical centre from the pan axis (before and after the
move), and every localized position.

An axis's covariance (4 x 4) is over its small change as `Axis.moved_across` takes it at
the axis written with its point the foot of the perpendicular from the frame's origin:
its direction towards e1, e2 (rad), then the line's crossing of the plane through that
point across the axis, along e1, e2 (mm).
"""

from __future__ import annotations

import numpy as np

from core.geometry.estimates import CameraPose
from core.geometry.kinematics import Axis, Pose, miss_distance_mm, skew_angle_deg
from core.procedures.adjustment.assembly import (
    MOVED_MAIN,
    PAN,
    REFERENCE,
    TILT,
    Assembled,
    pose_key,
)
from core.procedures.adjustment.covariance import JointCovariance, derivatives, propagated
from core.procedures.adjustment.parameters import AXIS, State
from core.procedures.adjustment.problem import prior_difference
from core.procedures.offset import azimuth_deg


class JointFigures:
    """The solution `state` of `assembled` with the covariance of its unknowns."""

    def __init__(self, assembled: Assembled, state: State, covariance: JointCovariance):
        self.assembled, self.state, self.covariance = assembled, state, covariance

    def figure(self, function, keys: list[str]) -> tuple[np.ndarray, np.ndarray]:
        """`function(state)` (an array) and its covariance over the blocks `keys`."""
        return propagated(self.state, self.covariance, function, self._present(keys))

    def gradient(self, function, keys: list[str]) -> np.ndarray:
        """`function(state)`'s derivatives with respect to every unknown (figures,
        unknowns), over the blocks `keys` it depends on."""
        return derivatives(self.state, function, self._present(keys))[1]

    def _present(self, keys: list[str]) -> list[str]:
        """The blocks of `keys` that the state has and does not hold at their values."""
        return [k for k in keys if k in self.state and self.state.sizes[k]]

    def block(self, key: str) -> np.ndarray:
        return self.covariance.block(self.state.columns(key))

    def pose(self, key: str) -> CameraPose:
        return CameraPose(self.state[key], self.block(key))

    # --- frames ------------------------------------------------------------------------

    @property
    def places_main(self) -> bool:
        """Whether the main camera's frame is known in the world (it is the world, or its
        pose in aux1 is a block)."""
        return self.assembled.world != REFERENCE or pose_key("main") in self.state

    def main_keys(self, moved: bool = False) -> list[str]:
        """The blocks the main camera's frame (at pan = tilt = 0) in the world hangs on."""
        if moved:
            return [MOVED_MAIN]
        return [pose_key("main")] if self.assembled.world == REFERENCE else []

    def main_in_world(self, state: State, moved: bool = False) -> Pose:
        if moved:
            return state[MOVED_MAIN]
        return state[pose_key("main")] if self.assembled.world == REFERENCE else \
            Pose.identity()

    # --- axes --------------------------------------------------------------------------

    def axis(self, key: str, in_main: bool = False, moved: bool = False
             ) -> tuple[Axis, np.ndarray]:
        """Axis `key` in the world, or in the main camera's frame (after the move when
        `moved`), with its covariance (see the module)."""
        nominal, change, keys = self.axis_change(key, in_main, moved)
        _, covariance = self.figure(change, keys)
        return nominal, covariance

    def axis_and_std(self, key: str, in_main: bool = False) -> tuple[Axis, float, float]:
        """Axis `key` in the world or in the main camera's frame (as `axis` writes it),
        with its one-sigma of direction (deg) and of position (mm), each the root mean
        square length of its error across the axis (the sum of two coordinates'
        variances, widened for that sum's degrees of freedom: `JointCovariance.totals`)."""
        nominal, change, keys = self.axis_change(key, in_main)
        direction, position = self.covariance.totals(self.gradient(change, keys),
                                                     [[0, 1], [2, 3]])
        return nominal, float(np.degrees(np.sqrt(direction))), float(np.sqrt(position))

    def axis_change(self, key: str, in_main: bool, moved: bool = False):
        """Axis `key` as written (see `axis`), the function of a state that gives its
        change from it (the module's four coordinates), and the blocks it depends on."""

        def written(state: State) -> Axis:
            axis = state[key]
            return axis.moved(self.main_in_world(state, moved).inverse()) if in_main else axis

        nominal = written(self.state).normalized()
        keys = [key] + (self.main_keys(moved) if in_main else [])
        return nominal, (lambda s: prior_difference(AXIS, written(s), nominal)), keys

    def skew_and_miss(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """How far tilt is from perpendicular to pan (deg) and how far the axes miss each
        other (mm), each with its one-sigma."""
        value, covariance = self.figure(lambda s: np.array([
            skew_angle_deg(s[PAN], s[TILT]), miss_distance_mm(s[PAN], s[TILT])]),
            [PAN, TILT])
        std = np.sqrt(np.diag(covariance))
        return (float(value[0]), float(std[0])), (float(value[1]), float(std[1]))

    # --- the offset --------------------------------------------------------------------

    def offset(self, moved: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(distance mm, azimuth deg, move of the optical centre onto the pan axis in the
        camera's frame (3) mm) and their covariance (5 x 5), before the move or after
        it."""
        return self.figure(lambda state: self.offset_at(state, moved), self.offset_keys(moved))

    def offset_at(self, state: State, moved: bool = False) -> np.ndarray:
        """The offset's figures (as `offset` gives them) at `state`."""
        axis = state[PAN].moved(self.main_in_world(state, moved).inverse())
        move = axis.foot(np.zeros(3))
        return np.concatenate([[np.linalg.norm(move), azimuth_deg(axis)], move])

    def offset_keys(self, moved: bool = False) -> list[str]:
        """The blocks the offset's figures depend on."""
        return [PAN] + self.main_keys(moved)

    # --- positions ---------------------------------------------------------------------

    def centroid(self, position: str) -> np.ndarray:
        """The centroid (mm, in the target's frame) of the target localized at `position`
        (the target of its first frame)."""
        frame = next(f for f in self.assembled.frames.values() if f.position == position)
        return self.assembled.imageset.targets[frame.target].object_points().mean(axis=0)

    def positions_at(self, state: State, centroids: dict[str, np.ndarray]
                     ) -> dict[str, np.ndarray]:
        """Every position's centroid in main at another `state` (mm)."""
        into_main = self.main_in_world(state).inverse()
        return {n: into_main.apply(state[f"target {n}"].apply(c)) for n, c in centroids.items()}

    def positions_and_covariance(self, centroids: dict[str, np.ndarray]
                                 ) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """Every position's centroid in main and their joint covariance (3P x 3P, in the
        names' order), for the distances between them."""
        names = list(centroids)
        keys = [f"target {n}" for n in names] + self.main_keys()

        def all_xyz(state: State) -> np.ndarray:
            into_main = self.main_in_world(state).inverse()
            return np.concatenate([into_main.apply(state[f"target {n}"].apply(centroids[n]))
                                   for n in names])

        value, covariance = self.figure(all_xyz, keys)
        return {n: value[3 * k:3 * k + 3] for k, n in enumerate(names)}, covariance

    # --- readings ----------------------------------------------------------------------

    def reading_errors(self, keys: list[str]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Shots' reading errors (deg: pan, tilt) and their one-sigma, {key: (errors,
        sigma)}, from one propagation over them all."""
        if not keys:
            return {}
        std = np.sqrt(np.diag(self.covariance.block(self.state.column_indices(keys))))
        ends = np.cumsum([self.state.sizes[key] for key in keys])
        return {key: (np.asarray(self.state[key], float), part)
                for key, part in zip(keys, np.split(std, ends[:-1]), strict=True)}
