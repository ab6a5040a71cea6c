"""The unknowns of the joint adjustment: named blocks of parameters and their current
values.

Every block is moved from its current value by a small change, and the adjustment
always linearizes at the current value (the change zero): a pose by
`core.geometry.kinematics.Pose.perturbed` (rotation vector, rad, then translation, mm,
in its outer frame), an axis by `Axis.moved_across` (its direction towards e1, e2, rad,
then its point along them, mm), a camera's intrinsics additively (px, and the
distortion coefficients as they are), the readings' errors of a shot additively (deg).
So the covariance the adjustment ends with is over those changes at the solution, which
is what every reported one-sigma is derived from.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis, Pose

POSE, AXIS, INTRINSICS, READINGS = "pose", "axis", "intrinsics", "readings"
SIZES = {POSE: 6, AXIS: 4}
FOCAL_AND_CENTRE = ("fx", "fy", "cx", "cy")


@dataclass(frozen=True, eq=False)
class Intrinsics:
    """A camera's model with the parameters the adjustment moves: a subset of fx, fy,
    cx, cy (or one focal length "f" that keeps the aspect ratio), and every distortion
    coefficient."""

    model: CameraModel
    free: tuple[str, ...]

    @classmethod
    def of(cls, model: CameraModel, fix_principal_point: bool = False,
           fix_aspect_ratio: bool = False) -> Intrinsics:
        focal = ("f",) if fix_aspect_ratio else ("fx", "fy")
        centre = () if fix_principal_point else ("cx", "cy")
        return cls(model, focal + centre + tuple(f"d{k}" for k in
                                                range(model.dist_coeffs.size)))

    @property
    def size(self) -> int:
        return len(self.free)

    def moved(self, change: np.ndarray) -> Intrinsics:
        k = self.model.camera_matrix.copy()
        d = self.model.dist_coeffs.copy()
        for name, amount in zip(self.free, change, strict=True):
            if name == "f":  # fx and fy together, in their ratio
                ratio = k[0, 0] / k[1, 1]
                k[1, 1] += amount
                k[0, 0] += amount * ratio
            elif name in FOCAL_AND_CENTRE:
                i, j = {"fx": (0, 0), "fy": (1, 1), "cx": (0, 2), "cy": (1, 2)}[name]
                k[i, j] += amount
            else:
                d[int(name[1:])] += amount
        return replace(self, model=CameraModel(k, d, self.model.image_size))

    def columns(self, opencv_jacobian: np.ndarray) -> np.ndarray:
        """The Jacobian over the free parameters from cv2.projectPoints' (2N, 10 + nd):
        its columns 6-7 are fx, fy, 8-9 cx, cy, 10... the distortion coefficients."""
        out = np.empty((opencv_jacobian.shape[0], self.size))
        k = self.model.camera_matrix
        for column, name in enumerate(self.free):
            if name == "f":
                out[:, column] = opencv_jacobian[:, 6] * k[0, 0] / k[1, 1] + opencv_jacobian[:, 7]
            elif name in FOCAL_AND_CENTRE:
                out[:, column] = opencv_jacobian[:, 6 + FOCAL_AND_CENTRE.index(name)]
            else:
                out[:, column] = opencv_jacobian[:, 10 + int(name[1:])]
        return out


@dataclass(frozen=True)
class Block:
    """A block of unknowns: `key` names it ("pose aux2", "axis pan", "readings 17"),
    `kind` says how its value moves; a block of `size` 0 is held at its value."""

    key: str
    kind: str
    size: int


def moved(value, kind: str, change: np.ndarray):
    """`value` moved by `change` as a block of `kind` moves."""
    if kind == POSE:
        return value.perturbed(change)
    if kind == AXIS:
        return value.moved_across(change)
    if kind == INTRINSICS:
        return value.moved(change)
    return value + change


class State:
    """The blocks in a fixed order (their columns in the Jacobian) and their values."""

    def __init__(self, blocks: list[Block], values: dict[str, object]):
        self.blocks = blocks
        self.values = values
        self.offsets: dict[str, int] = {}
        self.sizes = {block.key: block.size for block in blocks}
        column = 0
        for block in blocks:
            self.offsets[block.key] = column
            column += block.size
        self.size = column
        self._block_of_column = np.repeat(np.arange(len(blocks)), [b.size for b in blocks])

    @classmethod
    def of(cls, values: dict[str, object], held: frozenset[str] = frozenset()) -> State:
        """A state of these values ({key: Pose, Axis, Intrinsics or readings array}), the
        blocks in the order given; those in `held` keep their values (no unknowns)."""
        blocks = []
        for key, value in values.items():
            if isinstance(value, Pose):
                kind, size = POSE, 6
            elif isinstance(value, Axis):
                kind, size = AXIS, 4
            elif isinstance(value, Intrinsics):
                kind, size = INTRINSICS, value.size
            else:
                kind, size = READINGS, len(value)
            blocks.append(Block(key, kind, 0 if key in held else size))
        return cls(blocks, {key: value if not isinstance(value, list | tuple) else
                            np.asarray(value, float) for key, value in values.items()})

    def __getitem__(self, key: str):
        return self.values[key]

    def __contains__(self, key: str) -> bool:
        return key in self.values

    def columns(self, key: str) -> slice:
        start = self.offsets[key]
        return slice(start, start + self.sizes[key])

    def column_indices(self, keys) -> np.ndarray:
        """The columns of the blocks `keys`, in their order (an index array)."""
        return np.concatenate([np.arange(self.offsets[k], self.offsets[k] + self.sizes[k])
                               for k in keys] + [np.zeros(0, int)])

    def started_from(self, solved: State) -> State:
        """This state with the values of `solved` for the blocks both have (a problem
        changed a little, started where the earlier one ended)."""
        return State(self.blocks, {key: solved.values[key] if key in solved else value
                                   for key, value in self.values.items()})

    def stepped(self, change: np.ndarray) -> State:
        """This state moved by `change` (one entry per column); a block whose change is
        zero keeps its value (a figure's numerical derivative moves one column of
        hundreds of blocks)."""
        values = dict(self.values)
        for index in np.unique(self._block_of_column[np.flatnonzero(change)]):
            block = self.blocks[index]
            start = self.offsets[block.key]
            values[block.key] = moved(values[block.key], block.kind,
                                      change[start:start + block.size])
        return State(self.blocks, values)
