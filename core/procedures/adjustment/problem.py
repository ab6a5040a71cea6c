"""The joint adjustment's least-squares problem: every detected point of every image, and
the priors, as whitened residuals with their sparse analytic Jacobian.

A point's residual is its projection minus its detection, over the corner noise of its
camera (px) times the point's own sigma scale (1 for a cleanly found corner, more for one
the detector found less well: `Detection.sigma_scale`); each shot's reading errors have
a prior of the readings' noise (deg); a block known from elsewhere (a camera's
intrinsics given with the set, say) has a prior of its covariance. Points far from
their projection weigh less (Huber's loss, from `HUBER_SIGMAS` corner noises on), so
that a stray corner does not drag the fit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.geometry.rotations import rotation_vector
from core.procedures.adjustment.parameters import AXIS, INTRINSICS, POSE, State

HUBER_SIGMAS = 3.0


@dataclass(frozen=True, eq=False)
class Observation:
    """One image: the target's points (N, 3, mm) carried by `links` into the camera whose
    intrinsics are block `camera`, detected at `points_px` (N, 2). `cluster` numbers the
    image (its points' errors may be correlated: see the covariance). `noise` names the
    group whose corner noise its points have (a camera's corners of one kind of target in
    one role: a chessboard's corners and a circle grid's dots are not found as well, and
    a camera sees its boards of different roles at different distances and angles: on
    the twin the auxiliary cameras' rig views have corners 1.25 times as noisy as their
    intrinsics views); the camera's block when empty. `sigma_scale` (N,): each point's
    noise over its group's (the detection's `sigma_scale`); None: 1 for every point."""

    image: str
    camera: str
    object_points: np.ndarray
    points_px: np.ndarray
    links: tuple
    cluster: int
    role: str = ""
    noise: str = ""
    sigma_scale: np.ndarray | None = None

    @property
    def noise_group(self) -> str:
        return self.noise or self.camera

    def in_camera(self, state: State) -> np.ndarray:
        points = self.object_points
        for link in self.links:
            points = link.apply(points, state)
        return points


@dataclass(frozen=True, eq=False)
class Prior:
    """Blocks `keys` known from elsewhere, together, as `values` with the inverse
    covariance W^T W of their changes (W (size, size), the blocks' sizes summed in their
    order)."""

    keys: tuple[str, ...]
    values: tuple
    whitener: np.ndarray

    @classmethod
    def of(cls, key: str, value, whitener: np.ndarray) -> Prior:
        """One block's prior."""
        return cls((key,), (value,), whitener)


def prior_difference(kind: str, current, prior) -> np.ndarray:
    """The change of `prior`'s block coordinates that gives `current` (to first order)."""
    if kind == POSE:
        return np.concatenate([rotation_vector(current.R @ prior.R.T), current.t - prior.t])
    if kind == AXIS:
        e1, e2 = prior.across()
        n0 = prior.direction
        # where the current line crosses the plane through the prior's point across it
        along = -((current.point_mm - prior.point_mm) @ n0) / (current.direction @ n0)
        crossing = current.point_mm + along * current.direction - prior.point_mm
        return np.array([current.direction @ e1, current.direction @ e2, crossing @ e1,
                         crossing @ e2])
    if kind == INTRINSICS:
        return _intrinsics_vector(current) - _intrinsics_vector(prior)
    return np.asarray(current, float) - np.asarray(prior, float)


def _intrinsics_vector(intrinsics) -> np.ndarray:
    k, d = intrinsics.model.camera_matrix, intrinsics.model.dist_coeffs
    named = {"fx": k[0, 0], "fy": k[1, 1], "f": k[1, 1], "cx": k[0, 2], "cy": k[1, 2]}
    return np.array([named[name] if name in named else d[int(name[1:])]
                     for name in intrinsics.free])


@dataclass
class Evaluation:
    """The whitened residuals and their Jacobian at a state, with what the covariance and
    the noise estimates need: each point's row pair, each observation's rows, the
    robust weights, which rows are priors."""

    residuals: np.ndarray
    jacobian: object  # scipy.sparse.csr_matrix
    observation_rows: list[slice]
    point_weights: list[np.ndarray]
    pixel_residuals: list[np.ndarray]  # (N, 2) px, unweighted, per observation
    prior_rows: slice
    reading_rows: slice
    robust_cost: float  # Huber's loss of the points, plus the priors' squares

    def information(self):
        """J^T J (scipy.sparse CSR), an observation at a time: in the Jacobian as
        `JointProblem.evaluate` builds it, the rows of one observation share their
        columns, so its part is one small dense product (about five times quicker than
        the sparse product on a thousand images); the priors' and readings' rows after
        them are few."""
        from scipy import sparse

        jacobian = self.jacobian
        starts, indices, data = jacobian.indptr, jacobian.indices, jacobian.data
        rows, columns, values = [], [], []
        for span in self.observation_rows:
            first, last = starts[span.start], starts[span.stop]
            width = starts[span.start + 1] - first
            observed = indices[first:first + width]
            block = data[first:last].reshape(-1, width)
            rows.append(np.repeat(observed, width))
            columns.append(np.tile(observed, width))
            values.append((block.T @ block).ravel())
        tail = jacobian[self.prior_rows.start:]
        tail = (tail.T @ tail).tocoo()
        size = jacobian.shape[1]
        return sparse.csr_matrix((np.concatenate(values + [tail.data]),
                                  (np.concatenate(rows + [tail.row]),
                                   np.concatenate(columns + [tail.col]))), shape=(size, size))


class JointProblem:
    """Observations and priors over the blocks of a `State`; `readings` names the blocks
    of reading errors (each shot's), whose prior is the readings' noise."""

    def __init__(self, observations: list[Observation], priors: list[Prior],
                 readings: list[str]):
        self.observations = observations
        self.priors = priors
        self.readings = readings

    def evaluate(self, state: State, noise_px: dict[str, float], reading_noise_deg: float,
                 robust: bool = True, with_jacobian: bool = True) -> Evaluation:
        """Residuals and Jacobian at `state`, points over their noise `noise_px` (by
        noise group), reading errors over `reading_noise_deg`; without the
        Jacobian (None) when `with_jacobian` is false (where only the residuals matter)."""
        import cv2
        from scipy import sparse

        widths, columns, values, residuals = [], [], [], []  # the Jacobian's rows, as CSR
        observation_rows, point_weights, pixel_residuals = [], [], []
        row, loss = 0, 0.0
        for observation in self.observations:
            intrinsics = state[observation.camera]
            sigma = noise_px[observation.noise_group]
            if observation.sigma_scale is not None:
                sigma = sigma * observation.sigma_scale[:, None]  # (N, 1) px
            chain = [observation.object_points]
            for link in observation.links:
                chain.append(link.apply(chain[-1], state))
            in_camera = chain[-1]
            uv, jac = cv2.projectPoints(in_camera.reshape(-1, 1, 3), np.zeros(3), np.zeros(3),
                                        intrinsics.model.camera_matrix,
                                        intrinsics.model.dist_coeffs)
            error = uv.reshape(-1, 2) - observation.points_px
            pixel_residuals.append(error)
            count = len(error)
            whitened = error / sigma
            weight = np.ones(count)
            size = np.linalg.norm(whitened, axis=1)
            far = size > HUBER_SIGMAS if robust else np.zeros(count, bool)
            weight[far] = HUBER_SIGMAS / size[far]
            loss += float(np.sum(size[~far] ** 2)
                          + np.sum(2 * HUBER_SIGMAS * size[far] - HUBER_SIGMAS ** 2))
            scale = (np.sqrt(weight)[:, None] / sigma * np.ones((1, 2))).ravel()  # per row
            point_weights.append(weight)
            residuals.append(whitened.ravel() * np.repeat(np.sqrt(weight), 2))
            observation_rows.append(slice(row, row + 2 * count))
            if not with_jacobian:
                row += 2 * count
                continue
            facing = jac[:, 3:6].reshape(count, 2, 3)  # d uv / d the current link's output
            blocks = [(observation.camera, intrinsics.columns(jac))]
            for k in range(len(observation.links) - 1, -1, -1):
                link = observation.links[k]
                for key, d_out in link.derivatives(chain[k], state):
                    if state.sizes[key]:  # not held at its value
                        blocks.append((key, (facing @ d_out).reshape(2 * count, -1)))
                facing = facing @ link.rotation(state)
            merged = {}  # a block that two links move is one block of columns
            for key, block in blocks:
                merged[key] = merged[key] + block if key in merged else block
            observed = np.concatenate([state.offsets[key] + np.arange(block.shape[1])
                                       for key, block in merged.items()])
            widths.append(np.full(2 * count, len(observed)))
            columns.append(np.tile(observed, 2 * count))
            values.append((np.hstack(list(merged.values())) * scale[:, None]).ravel())
            row += 2 * count
        prior_start = row
        kinds = {b.key: b.kind for b in state.blocks}
        for prior in self.priors:
            difference = np.concatenate([prior_difference(kinds[key], state[key], value)
                                         for key, value in zip(prior.keys, prior.values,
                                                               strict=True)])
            residuals.append(prior.whitener @ difference)
            size = len(difference)
            prior_columns = np.concatenate([state.offsets[key] + np.arange(state.sizes[key])
                                            for key in prior.keys])
            widths.append(np.full(size, len(prior_columns)))
            columns.append(np.tile(prior_columns, size))
            values.append(prior.whitener.ravel())
            row += size
        reading_start = row
        for key in self.readings:
            errors = np.asarray(state[key], float)
            residuals.append(errors / reading_noise_deg)
            widths.append(np.ones(len(errors), int))
            columns.append(state.offsets[key] + np.arange(len(errors)))
            values.append(np.full(len(errors), 1.0 / reading_noise_deg))
            row += len(errors)
        jacobian = None
        if with_jacobian:
            starts = np.concatenate([[0], np.cumsum(np.concatenate(widths))])
            jacobian = sparse.csr_matrix((np.concatenate(values), np.concatenate(columns),
                                          starts), shape=(row, state.size))
        residuals = np.concatenate(residuals)
        priors = residuals[prior_start:]
        return Evaluation(residuals, jacobian, observation_rows, point_weights,
                          pixel_residuals, slice(prior_start, reading_start),
                          slice(reading_start, row), loss + float(priors @ priors))
