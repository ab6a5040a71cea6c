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

    def __post_init__(self):
        self._grams: list[tuple[np.ndarray, np.ndarray]] | None = None

    def grams(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Each observation's columns and J_o^T J_o over them (dense), computed once: in
        the Jacobian as `JointProblem.evaluate` builds it, the rows of one observation
        share their columns, so its part is one small dense product (about five times
        quicker than the sparse product on a thousand images)."""
        if self._grams is None:
            jacobian = self.jacobian
            starts, indices, data = jacobian.indptr, jacobian.indices, jacobian.data
            self._grams = []
            for span in self.observation_rows:
                first, last = starts[span.start], starts[span.stop]
                width = starts[span.start + 1] - first
                block = data[first:last].reshape(-1, width)
                self._grams.append((indices[first:first + width], block.T @ block))
        return self._grams

    def information(self):
        """J^T J (scipy.sparse CSR): the observations' `grams`, then the priors' and
        readings' rows after them, which are few."""
        from scipy import sparse

        grams = self.grams()
        rows = [np.repeat(columns, len(columns)) for columns, _ in grams]
        columns = [np.tile(columns, len(columns)) for columns, _ in grams]
        tail = self.jacobian[self.prior_rows.start:]
        tail = (tail.T @ tail).tocoo()
        size = self.jacobian.shape[1]
        return sparse.csr_matrix((np.concatenate([g.ravel() for _, g in grams] + [tail.data]),
                                  (np.concatenate(rows + [tail.row]),
                                   np.concatenate(columns + [tail.col]))), shape=(size, size))


class JointProblem:
    """Observations and priors over the blocks of a `State`; `readings` names the blocks
    of reading errors (each shot's), whose prior is the readings' noise.

    The observations are evaluated a chain at a time (`_Chains`): those of one camera
    whose links are of the same kinds in the same order, their points stacked, so that
    every link and derivative is one array operation over all their images; the
    Jacobian's sparsity, the same at every state of the same blocks, is laid out once
    (`_Layout`) and only its values are filled at each evaluation."""

    def __init__(self, observations: list[Observation], priors: list[Prior],
                 readings: list[str]):
        self.observations = observations
        self.priors = priors
        self.readings = readings
        self._layout: _Layout | None = None

    def evaluate(self, state: State, noise_px: dict[str, float], reading_noise_deg: float,
                 robust: bool = True, with_jacobian: bool = True) -> Evaluation:
        """Residuals and Jacobian at `state`, points over their noise `noise_px` (by
        noise group), reading errors over `reading_noise_deg`; without the
        Jacobian (None) when `with_jacobian` is false (where only the residuals matter)."""
        from scipy import sparse

        if self._layout is None or self._layout.blocks is not state.blocks:
            self._layout = _Layout(self, state)
        layout = self._layout
        residuals = np.empty(layout.rows)
        errors = np.empty((layout.point_count, 2))
        weights = np.empty(layout.point_count)
        data = np.empty(len(layout.indices)) if with_jacobian else None
        loss = 0.0
        for chains in layout.chains:
            loss += chains.evaluate(state, noise_px, robust, residuals, errors, weights, data)
        kinds = {b.key: b.kind for b in state.blocks}
        differences = [prior.whitener @ np.concatenate([
            prior_difference(kinds[key], state[key], value)
            for key, value in zip(prior.keys, prior.values, strict=True)])
            for prior in self.priors]
        residuals[layout.prior_rows] = np.concatenate(differences + [np.zeros(0)])
        residuals[layout.reading_rows] = np.concatenate(
            [np.asarray(state[key], float) for key in self.readings] + [np.zeros(0)]
        ) / reading_noise_deg
        jacobian = None
        if with_jacobian:
            data[layout.prior_data] = layout.prior_values
            data[layout.reading_data] = 1.0 / reading_noise_deg
            jacobian = sparse.csr_matrix((data, layout.indices.copy(), layout.starts.copy()),
                                         shape=(layout.rows, state.size))
        priors = residuals[layout.prior_rows.start:]
        ends, some = layout.point_ends, bool(layout.observation_rows)
        return Evaluation(residuals, jacobian, layout.observation_rows,
                          np.split(weights, ends) if some else [],
                          np.split(errors, ends) if some else [],
                          layout.prior_rows, layout.reading_rows,
                          loss + float(priors @ priors))


class _Chains:
    """The observations of one camera whose chains have links of the same kinds in the
    same order and the same columns in their rows (`members`, their indices among the
    problem's observations), their points stacked (P of them): `image` (P,) the member
    of each point, `points` (P,) its place among all the problem's points, `data`
    (P, 2 x width) where its two rows' values go in the Jacobian's CSR data. Each row
    of a member has `width` columns: the camera's intrinsics at `camera_places`, and
    for each link (in the chain's order) each of its slots at its places (None: a block
    held at its value), each place a slice of the row."""

    def __init__(self, problem: JointProblem, members: list[int], camera_places: tuple,
                 slot_places: tuple, width: int, point_starts: np.ndarray,
                 data_starts: np.ndarray):
        observations = [problem.observations[m] for m in members]
        first = observations[0]
        self.camera = first.camera
        self.kinds = [type(link) for link in first.links]
        self.links = [[o.links[k] for o in observations] for k in range(len(self.kinds))]
        counts = np.array([len(o.points_px) for o in observations])
        self.image = np.repeat(np.arange(len(members)), counts)
        within = np.arange(len(self.image)) - np.repeat(np.cumsum(counts) - counts, counts)
        self.points = point_starts[members][self.image] + within
        self.data = (data_starts[members][self.image] + 2 * width * within)[:, None] + \
            np.arange(2 * width)
        self.object_points = np.concatenate([o.object_points for o in observations])
        self.points_px = np.concatenate([o.points_px for o in observations])
        self.sigma_scale = np.concatenate([np.ones(len(o.points_px)) if o.sigma_scale is None
                                           else o.sigma_scale for o in observations])
        self.noise_groups = [o.noise_group for o in observations]
        self.camera_places = slice(*camera_places)
        self.slot_places = [[None if places is None else slice(*places) for places in link]
                            for link in slot_places]
        self.width = width

    def evaluate(self, state: State, noise_px: dict[str, float], robust: bool,
                 residuals: np.ndarray, errors: np.ndarray, weights: np.ndarray,
                 data: np.ndarray | None) -> float:
        """These observations' whitened residuals, pixel errors (px), robust weights and
        (when `data` is given) Jacobian values written into the problem's arrays at
        their places; returns their Huber loss."""
        import cv2

        intrinsics = state[self.camera]
        image = self.image
        sigma = np.array([noise_px[g] for g in self.noise_groups])[image] * self.sigma_scale
        chain, rotations = [self.object_points], []
        for kind, links in zip(self.kinds, self.links, strict=True):
            rotation, translation = kind.motions(links, state)
            rotations.append(rotation)
            chain.append(np.einsum("pij,pj->pi", rotation[image], chain[-1])
                         + translation[image])
        uv, jac = cv2.projectPoints(chain[-1].reshape(-1, 1, 3), np.zeros(3), np.zeros(3),
                                    intrinsics.model.camera_matrix,
                                    intrinsics.model.dist_coeffs)
        error = uv.reshape(-1, 2) - self.points_px
        whitened = error / sigma[:, None]
        size = np.linalg.norm(whitened, axis=1)
        far = size > HUBER_SIGMAS if robust else np.zeros(len(size), bool)
        weight = np.ones(len(size))
        weight[far] = HUBER_SIGMAS / size[far]
        loss = float(np.sum(size[~far] ** 2)
                     + np.sum(2 * HUBER_SIGMAS * size[far] - HUBER_SIGMAS ** 2))
        root = np.sqrt(weight)
        errors[self.points] = error
        weights[self.points] = weight
        rows = residuals[:2 * len(weights)].reshape(-1, 2)
        rows[self.points] = whitened * root[:, None]
        if data is None:
            return loss
        count = len(error)
        values = np.zeros((count, 2, self.width))
        facing = jac[:, 3:6].reshape(count, 2, 3)  # d uv / d the current link's output
        if self.camera_places.stop > self.camera_places.start:
            values[:, :, self.camera_places] = intrinsics.columns(jac).reshape(count, 2, -1)
        for k in range(len(self.kinds) - 1, -1, -1):
            onward = facing @ rotations[k][image]
            blocks = self.kinds[k].derivatives(self.links[k], rotations[k], chain[k], image,
                                               state, facing, onward)
            for places, block in zip(self.slot_places[k], blocks, strict=True):
                if places is not None:  # a block that two links move adds up
                    values[:, :, places] += block
            facing = onward
        values *= (root[:, None] / sigma[:, None])[:, :, None]
        data[self.data] = values.reshape(count, -1)
        return loss


class _Layout:
    """The Jacobian's sparsity for the blocks of a state (`blocks`): each observation's
    rows (its points' pairs, in the problem's order), then the priors' rows and the
    readings' rows; every row of an observation has the same columns, its camera's
    intrinsics and then the blocks of its links from the last to the first. Holds the
    CSR `indices` and row `starts`, the observations grouped into `_Chains`, and the
    priors' values (constant)."""

    def __init__(self, problem: JointProblem, state: State):
        self.blocks = state.blocks
        counts = np.array([len(o.points_px) for o in problem.observations], int)
        self.point_count = int(counts.sum())
        self.point_ends = np.cumsum(counts)[:-1]
        point_starts = np.cumsum(counts) - counts
        self.observation_rows = [slice(2 * int(s), 2 * int(s + c))
                                 for s, c in zip(point_starts, counts, strict=True)]
        columns, widths, groups = [], [], {}
        for index, observation in enumerate(problem.observations):
            observed, places = _row_columns(observation, state)
            columns.append(np.tile(observed, 2 * counts[index]))
            widths.append(np.full(2 * counts[index], len(observed)))
            groups.setdefault((observation.camera,
                               tuple(type(link) for link in observation.links), places,
                               len(observed)), []).append(index)
        data_starts = np.cumsum([0] + [len(c) for c in columns])[:-1]
        self.chains = [_Chains(problem, members, camera_places, slot_places, width,
                               point_starts, data_starts)
                       for (_, _, (camera_places, slot_places), width), members
                       in groups.items()]
        row, data_start = 2 * self.point_count, int(sum(len(c) for c in columns))
        prior_values = []
        for prior in problem.priors:
            size = len(prior.whitener)
            prior_columns = state.column_indices(prior.keys)
            widths.append(np.full(size, len(prior_columns)))
            columns.append(np.tile(prior_columns, size))
            prior_values.append(prior.whitener.ravel())
        self.prior_values = np.concatenate(prior_values + [np.zeros(0)])
        self.prior_data = slice(data_start, data_start + len(self.prior_values))
        prior_size = sum(len(p.whitener) for p in problem.priors)
        self.prior_rows = slice(row, row + prior_size)
        row += prior_size
        reading_size = sum(state.sizes[key] for key in problem.readings)
        for key in problem.readings:
            widths.append(np.ones(state.sizes[key], int))
            columns.append(state.column_indices([key]))
        self.reading_rows = slice(row, row + reading_size)
        self.reading_data = slice(self.prior_data.stop, self.prior_data.stop + reading_size)
        self.rows = row + reading_size
        self.indices = np.concatenate(columns + [np.zeros(0, int)])
        self.starts = np.concatenate([[0], np.cumsum(np.concatenate(widths + [np.zeros(0,
                                                                                      int)]))])


def _row_columns(observation: Observation, state: State) -> tuple[np.ndarray, tuple]:
    """The columns of each of an observation's rows (its camera's intrinsics, then the
    blocks of its links from the last to the first, each block once) and where in a row
    each derivative goes: (the camera's places, for each link in the chain's order the
    places of each of its slots, None for a block held at its value), places as (first,
    end) in a row."""
    keys = [observation.camera] + [slot.key for link in reversed(observation.links)
                                   for slot in link.slots()]
    start, place = 0, {}
    for key in dict.fromkeys(keys):
        place[key] = start
        start += state.sizes[key]
    observed = state.column_indices(list(place))
    camera = (place[observation.camera],
              place[observation.camera] + state.sizes[observation.camera])
    slots = tuple(tuple(None if not state.sizes[slot.key] else
                        (place[slot.key] + slot.first, place[slot.key] + slot.first + slot.count)
                        for slot in link.slots()) for link in observation.links)
    return observed, (camera, slots)
