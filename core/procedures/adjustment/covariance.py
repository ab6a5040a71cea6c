"""The covariance of every unknown of the joint adjustment, and of every figure derived
from them.

A detector's errors are not independent within one image: its points share part of
their error (a slight shift or scale of the whole pattern, from blur, light or the
lens), so the usual covariance (J^T J)^-1 is too small. The covariance here lets the
residuals of one image (a cluster) be correlated in any way and assumes only the images
independent (the "sandwich"):
    V = H^-1 (sum_c g_c g_c^T + priors' information) H^-1,  H = J^T J,  g_c = J_c^T r_c,
over the whitened residuals at the solution, each image's residuals first widened by
its leverage, (I - H_cc)^-1/2 r_c ("CR2": what the fit pulled towards an image that
weighs much is given back). A shot's reading errors are
as random as its images' errors: their prior's residuals join the score of the shot's
cluster (the images of one shot are one cluster), where a prior from elsewhere (given
intrinsics) enters as the information it is.

That holds for unknowns that several images share. An unknown that only one image sees
(the board's pose in an intrinsics view, a single-image shot's reading error) has a
zero score in that image at the solution, so the sandwich cannot see its spread. For
those ("local" unknowns) the covariance is the usual one given the shared unknowns, its
image's part scaled by that image's own residual variance s_c^2 (over its points' rows)
and its shot's readings' prior part as it is (the readings' noise is the turntable's,
not the image's: a localized position's σ is mostly its shots' reading errors, and
scaled by its dots' noise the near positions' σ came out 0.7 times and the far ones' 1.3
times what the readings give on the twin's renders, whose dots are noisier as they are
smaller), plus what the shared unknowns' uncertainty carries into them:
    V_ll = H_ll^-1 (s_c^2 H_ll,points + H_ll,readings) H_ll^-1 + D V_gg D^T,
    V_lg = D V_gg,  D = -H_ll^-1 H_lg.

The sandwich is an estimate from the clusters' scores, and a noisy one where few
clusters carry a figure: the pan axis's position in the main camera's frame hangs on
the main camera's views of a few sweeps. Its variance then spreads like a chi-square of
few degrees of freedom ν, and an error over such a σ spreads like Student's t: its RMS
is sqrt(ν / (ν - 2)), not 1. Each figure's σ is therefore widened by that factor, with
ν its own (Satterthwaite's, as Bell and McCaffrey give it for CR2, combined over the
robust, the local and the priors' parts as Welch and Satterthwaite do): the σ a figure
reports is the spread of its error, as a one-sigma promises. A σ of an error vector's
length (an axis's direction across it: two coordinates) is the root of a sum of
variances, and is widened for the ν of that sum (`JointCovariance.totals`), which is
larger than each coordinate's when they are not carried by the same few clusters.

Before any image is taken, the same covariance can be had in expectation
(`covariance(..., expected=True)`, for a planned acquisition: `core.planning`): with the
noises the true ones, each cluster's CR2 score has the expected outer product J_c^T J_c,
so the sandwich is H^-1, each image's residual variance is 1, and the degrees of freedom
(which depend on the Jacobian alone) are those the calibration of those images will have.

Derived figures (a distance, an axis in another frame, a position) take their
covariance by propagation: the numeric Jacobian of the figure with respect to the
unknowns it depends on, G V G^T, each row then widened for its ν.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from core.errors import DegenerateGeometry
from core.procedures.adjustment.parameters import State
from core.procedures.adjustment.problem import JointProblem
from core.procedures.adjustment.solver import (
    Solution,
    inverse_information,
    singular_equations,
)
from core.procedures.checkpoints import Checkpoint, checked

DERIVATIVE_STEP = 1e-6  # rad, mm, px, deg: the unknowns' changes for numeric derivatives
FIGURES_AT_ONCE = 64  # figures whose degrees of freedom are found together (memory:
# this many times the clusters' columns, and times the unknowns)
LEAST_DEGREES_OF_FREEDOM = 3.0  # a figure carried by fewer effective clusters reports
# the σ of three (its variance widened threefold) rather than an unbounded one


def local_blocks(problem: JointProblem) -> dict[str, int]:
    """The blocks that only one image sees: {key: that image's cluster}."""
    seen = defaultdict(set)
    for observation in problem.observations:
        seen[observation.camera].add(observation.cluster)
        for link in observation.links:
            for key in _link_keys(link):
                seen[key].add(observation.cluster)
    return {key: next(iter(clusters)) for key, clusters in seen.items() if len(clusters) == 1}


def _link_keys(link) -> list[str]:
    keys = []
    for name in ("key", "axis", "readings"):
        value = getattr(link, name, None)
        if isinstance(value, str):
            keys.append(value)
    return keys


LEVERAGE_CAP = 0.99  # a residual direction this much fitted by the image's own unknowns


@dataclass
class _ClusterSpread:
    """What one cluster's score makes of a figure's variance and of its noise: over the
    columns its rows touch, its score g_c, B = J_c^T A_c J_c and C = J_c^T A_c^2 J_c, A_c its CR2
    stretch (I - H_cc)^-1/2."""

    columns: np.ndarray
    score: np.ndarray  # g_c = J_c^T A_c r_c
    stretched: np.ndarray  # B
    stretched_twice: np.ndarray  # C
    information: np.ndarray  # J_c^T J_c, the expected outer product of the score


def _cluster_score(jacobian, residuals: np.ndarray, inverse: np.ndarray) -> _ClusterSpread:
    """One cluster's score J_c^T (I - H_cc)^-1/2 r_c over the columns its rows touch
    (in its `_ClusterSpread`), H_cc = J_c H^-1 J_c^T its leverage
    ("CR2", Bell and McCaffrey): an image that weighs much in what it and the others
    share has residuals that the fit pulled towards itself, and its bare score J_c^T r_c
    undercounts their spread. Directions the cluster fits alone (its local unknowns,
    leverage near 1) carry no residual and are left as they are.

    H_cc has the rank of the few columns, not of the many rows: with H^-1 = L L^T over
    those columns and J_c L = U S W^T (thin), H_cc = U S^2 U^T, and a function of it that
    is 1 at 0 is I + U (f(S^2) - 1) U^T, so that everything is done in the columns'
    dimension."""
    columns = np.unique(jacobian.indices)
    part = jacobian[:, columns].toarray()
    values, vectors = np.linalg.eigh(inverse[np.ix_(columns, columns)])
    root = vectors * np.sqrt(np.clip(values, 0, None))  # L
    turned, singular, _ = np.linalg.svd(part @ root, full_matrices=False)  # U, S
    leverage = singular ** 2
    stretch = np.where(leverage < LEVERAGE_CAP,
                       1 / np.sqrt(np.clip(1 - leverage, 1e-12, None)), 1.0)
    along = part.T @ turned  # J_c^T U
    bare = part.T @ part
    return _ClusterSpread(columns,
                          part.T @ residuals + along @ ((stretch - 1) * (turned.T @ residuals)),
                          bare + (along * (stretch - 1)) @ along.T,
                          bare + (along * (stretch ** 2 - 1)) @ along.T, bare)


class _LocalCluster(NamedTuple):
    """A cluster with local unknowns: its index among the clusters, its local columns'
    places in `order`, H_ll^-1 and its two parts H_ll^-1 H_ll,points H_ll^-1 (`noisy`,
    scaled by s_c^2, `variance`, of `dof` degrees of freedom) and H_ll^-1 H_ll,readings
    H_ll^-1 (`known`)."""

    index: int
    places: slice
    inverse: np.ndarray
    noisy: np.ndarray
    known: np.ndarray
    variance: float
    dof: int


@dataclass
class _LocalPart:
    """The shared unknowns (`shared`, their columns) and the local ones (`order`), the
    local ones' dependence on the shared D (rows in `order`'s order, columns in
    `shared`'s), and each cluster with local unknowns."""

    shared: np.ndarray
    order: np.ndarray
    carry: np.ndarray
    blocks: list[_LocalCluster]


class _Scores:
    """Every cluster's `_ClusterSpread`, stacked: their columns one after another
    (`columns`, `cluster` the cluster of each, `starts` where each cluster's begin),
    their scores, and their B and C as block-diagonal matrices over those entries; with
    what it takes to write H^-1 over the shared unknowns alone (`robust_part`).
    `expected`: each cluster's squared score is taken at its expectation, h_c^T J_c^T
    J_c h_c (a planned acquisition's), not at its residuals'."""

    def __init__(self, spreads: list[_ClusterSpread], local: _LocalPart, inverse: np.ndarray,
                 expected: bool = False):
        from scipy import sparse

        self.expected = expected
        self.information = sparse.block_diag([s.information for s in spreads], format="csr") \
            if expected else None
        self.count = len(spreads)
        self.columns = np.concatenate([s.columns for s in spreads])
        self.cluster = np.concatenate([np.full(len(s.columns), k) for k, s in
                                       enumerate(spreads)])
        self.starts = np.cumsum([0] + [len(s.columns) for s in spreads[:-1]])
        self.score = np.concatenate([s.score for s in spreads])
        self.stretched = sparse.block_diag([s.stretched for s in spreads], format="csr")
        self.stretched_twice = sparse.block_diag([s.stretched_twice for s in spreads],
                                                 format="csr")
        place = np.full(len(inverse), -1)
        place[local.shared] = np.arange(len(local.shared))
        self.shared_entries = np.flatnonzero(place[self.columns] >= 0)
        self.shared_places = place[self.columns[self.shared_entries]]
        place[:] = -1
        place[local.order] = np.arange(len(local.order))
        self.local_entries = np.flatnonzero(place[self.columns] >= 0)
        self.local_places = place[self.columns[self.local_entries]]
        self.local_cluster = np.zeros(len(local.order), int)
        for block in local.blocks:
            self.local_cluster[block.places] = block.index
        self.local_inverse = sparse.block_diag([b.inverse for b in local.blocks] or
                                               [np.zeros((0, 0))], format="csr")
        self.carry, self.shared_size = local.carry, len(local.shared)
        try:  # S^-1 = H^-1 over the shared unknowns, as L L^T
            self.shared_factor = np.linalg.cholesky(inverse[np.ix_(local.shared,
                                                                   local.shared)])
        except np.linalg.LinAlgError:
            raise singular_equations() from None

    def robust_part(self, through: np.ndarray, groups: list[np.ndarray]
                    ) -> tuple[np.ndarray, np.ndarray]:
        """The sandwich's variance of each group's total over figures whose scores weigh
        the columns of `through` (h = H^-1 g, unknowns x figures; a group: the indices
        of the figures whose variances it sums), sum over its figures of
        sum_c (h_c^T g_c)^2, and the degrees of freedom of that total: under
        independent errors it is a quadratic form of the residuals whose matrix, summed
        over the group's figures, has the eigenvalues of the clusters' Gram matrix
            K = sum over the figures of (diag(h_c^T C_c h_c) - X),
            X_cd = q_c^T H^-1 q_d,  q_c = B_c h_c,
        so ν = tr(K)^2 / tr(K^2). H^-1 is taken over the shared unknowns, where it is
        small: with q_c split into its shared and local parts,
            X_cd = (q_cs + D^T q_cl)^T S^-1 (q_ds + D^T q_dl) + δ_cd q_cl^T H_ll^-1 q_cl,
        S^-1 = L L^T, and the first term's squares summed as |F^T F|^2, F = L^T Q, the
        group's figures' F stacked."""
        from scipy import sparse

        picked = through[self.columns]
        if self.expected:
            variance = np.sum(np.add.reduceat(picked * (self.information @ picked),
                                              self.starts), axis=0)
        else:
            variance = np.sum(np.add.reduceat(self.score[:, None] * picked, self.starts) ** 2,
                              axis=0)
        own = np.add.reduceat(picked * (self.stretched_twice @ picked), self.starts)
        weighted = self.stretched @ picked  # q_c = B_c h_c, every cluster's, every figure's
        on_local = np.zeros((len(self.local_cluster), picked.shape[1]))
        on_local[self.local_places] = weighted[self.local_entries]
        local_terms = np.zeros((self.count, picked.shape[1]))
        np.add.at(local_terms, self.local_cluster, on_local * (self.local_inverse @ on_local))
        dof = np.full(len(groups), np.inf)
        shape = (self.shared_size, self.count)
        for index, group in enumerate(groups):
            factors = []
            for figure in group:
                shared = sparse.csr_matrix((weighted[self.shared_entries, figure],
                                            (self.shared_places,
                                             self.cluster[self.shared_entries])),
                                           shape=shape).toarray()
                carried = sparse.csr_matrix((weighted[self.local_entries, figure],
                                             (self.local_places,
                                              self.cluster[self.local_entries])),
                                            shape=(len(self.local_cluster), self.count))
                factors.append(self.shared_factor.T @ (shared + (carried.T @ self.carry).T))
            factor = np.vstack(factors)  # F
            local = local_terms[:, group].sum(axis=1)
            across = np.sum(factor * factor, axis=0)  # the shared term's diagonal
            diagonal = across + local  # X_cc
            gram = factor.T @ factor if factor.shape[0] > factor.shape[1] else \
                factor @ factor.T  # the same squares either way: the smaller
            squares_x = float(np.sum(gram ** 2)) + 2 * float(local @ across) + float(local @ local)
            kept = own[:, group].sum(axis=1) - diagonal  # K_cc
            expected = float(np.sum(kept))
            squares = float(kept @ kept + squares_x - diagonal @ diagonal)
            if expected > 0 and squares > 0:
                dof[index] = expected ** 2 / squares
        return np.array([variance[group].sum() for group in groups]), dof


class JointCovariance:
    """The covariance of every unknown (`matrix`: the blocks' changes, in their own
    units) and what it takes to give a figure its σ with the robust estimate's noise in
    (`of`), or the σ of an error vector's length (`totals`)."""

    def __init__(self, matrix: np.ndarray, inverse: np.ndarray | None = None,
                 scores: _Scores | None = None,
                 prior_information: np.ndarray | None = None,
                 local: _LocalPart | None = None):
        self.matrix = matrix
        self._inverse, self._scores = inverse, scores
        self._prior_information, self._local = prior_information, local

    @classmethod
    def model_based(cls, information: np.ndarray) -> JointCovariance:
        """The usual covariance H^-1, which knows its noise (the Cramér–Rao bound, when
        the noises are the true ones): no figure's σ is widened."""
        return cls(inverse_information(information))

    def block(self, columns) -> np.ndarray:
        """The covariance of the unknowns in `columns` (a slice or index array)."""
        picked = np.arange(len(self.matrix))[columns]
        rows = np.zeros((len(picked), len(self.matrix)))
        rows[np.arange(len(picked)), picked] = 1.0
        return self.of(rows)

    def of(self, gradient: np.ndarray) -> np.ndarray:
        """The covariance of figures whose derivatives with respect to every unknown are
        the rows of `gradient` (figures, unknowns): G V G^T, each figure's row and column
        widened by sqrt(ν / (ν - 2)) for its effective degrees of freedom ν."""
        spread = self._spread(gradient)
        if self._scores is None or not len(gradient):
            return spread
        widen = np.sqrt(self._widening(gradient, [[k] for k in range(len(gradient))]))
        return widen[:, None] * spread * widen[None, :]

    def totals(self, gradient: np.ndarray, groups: list[list[int]]) -> np.ndarray:
        """The variance of each group's total: the sum of the variances of its figures
        (rows of `gradient`), the mean square length of an error vector, such as an
        axis's change of direction across it (two coordinates). It is widened for the
        degrees of freedom of that sum, not of each figure: the sum of two estimated
        variances is less noisy than either, and a figure of few degrees of freedom
        widened on its own would widen the total too much."""
        spread = np.diag(self._spread(gradient))
        variance = np.array([spread[group].sum() for group in groups])
        if self._scores is None:
            return variance
        return variance * self._widening(gradient, groups)

    def _spread(self, gradient: np.ndarray) -> np.ndarray:
        """G V G^T, not widened."""
        used = np.flatnonzero(np.any(gradient != 0, axis=0))  # the unknowns it depends on
        spread = gradient[:, used] @ self.matrix[np.ix_(used, used)] @ gradient[:, used].T
        return (spread + spread.T) / 2

    def _widening(self, gradient: np.ndarray, groups: list[list[int]]) -> np.ndarray:
        """ν / (ν - 2) for the total of each group of figures (disjoint groups of rows of
        `gradient`), about FIGURES_AT_ONCE rows at a time."""
        out, chunk, size = [], [], 0
        for group in groups + [None]:
            if chunk and (group is None or size + len(group) > FIGURES_AT_ONCE):
                rows = np.concatenate(chunk)
                places = np.split(np.arange(len(rows)), np.cumsum([len(g) for g in chunk])[:-1])
                out.append(self._widening_of(gradient[rows], places))
                chunk, size = [], 0
            if group is not None:
                chunk.append(np.asarray(group, int))
                size += len(group)
        return np.concatenate(out) if out else np.zeros(0)

    def _widening_of(self, gradient: np.ndarray, groups: list[list[int]]) -> np.ndarray:
        """ν / (ν - 2) for each group's total: its variance is the sum of a sandwich part,
        each local cluster's own part (its points' with that cluster's residual degrees
        of freedom, its readings' known) and the priors' part (known), and its ν is
        Welch and Satterthwaite's over them."""
        local = self._local
        on_local = gradient[:, local.order]
        shared_rows = np.zeros_like(gradient)
        shared_rows[:, local.shared] = gradient[:, local.shared] + on_local @ local.carry

        def summed(part: np.ndarray) -> np.ndarray:
            return np.array([part[group].sum() for group in groups])

        def local_form(block: _LocalCluster, matrix: np.ndarray) -> np.ndarray:
            picked = on_local[:, block.places]
            return summed(np.sum((picked @ matrix) * picked, axis=1))

        own_parts = [(local_form(b, b.noisy) * b.variance, b.dof) for b in local.blocks]
        known = sum((local_form(b, b.known) for b in local.blocks), np.zeros(len(groups)))
        through = self._inverse @ shared_rows.T  # h: each figure's weights on the scores
        robust, robust_dof = self._scores.robust_part(through, groups)
        total = robust + sum(part for part, _ in own_parts) + known
        if self._prior_information is not None:
            prior = np.sum(through * (self._prior_information @ through), axis=0)
            total = total + np.array([prior[group].sum() for group in groups])
        noise = robust ** 2 / robust_dof + sum(part ** 2 / dof for part, dof in own_parts)
        dof = np.where(noise > 0, total ** 2 / np.where(noise > 0, noise, 1.0), np.inf)
        return 1 + 2 / (np.maximum(dof, LEAST_DEGREES_OF_FREEDOM) - 2)  # ν / (ν - 2)


def covariance(problem: JointProblem, solution: Solution,
               checkpoint: Checkpoint | None = None, expected: bool = False
               ) -> JointCovariance:
    """The covariance of every unknown and of the figures derived from them;
    `checkpoint` is passed before each image's score (`core.procedures.checkpoints`).
    `expected`: the covariance that images of this problem's geometry will give, in
    expectation, where the solution's noises are the true ones (see the module): its
    residuals are not used."""
    state, evaluation = solution.state, solution.evaluation
    information = solution.information
    inverse = inverse_information(information)
    jacobian, residuals = evaluation.jacobian, evaluation.residuals
    local = local_blocks(problem)
    local_columns = defaultdict(list)  # cluster: the columns of its local unknowns
    for key, cluster in local.items():
        local_columns[cluster] += list(state.column_indices([key]))
    rows_of, readings_of = defaultdict(list), defaultdict(list)  # a cluster's rows, and
    # of those its shots' reading priors'
    for observation, rows in zip(problem.observations, evaluation.observation_rows,
                                 strict=True):
        rows_of[observation.cluster].append(np.arange(rows.start, rows.stop))
    external = list(range(evaluation.prior_rows.start, evaluation.prior_rows.stop))
    row = evaluation.reading_rows.start
    for key in problem.readings:  # a shot's reading prior is random with its images
        size = state.sizes[key]
        if key in local:
            rows_of[local[key]].append(np.arange(row, row + size))
            readings_of[local[key]] += range(row, row + size)
        else:
            external += range(row, row + size)
        row += size
    meat = None if expected else np.zeros_like(information)  # expected: H itself
    spreads, variance_of, dof_of, index_of = [], {}, {}, {}
    cluster_score = checked(_cluster_score, checkpoint)
    for cluster in sorted(rows_of):
        index_of[cluster] = len(spreads)
        rows = np.concatenate(rows_of[cluster])
        points = np.setdiff1d(rows, readings_of[cluster])
        own = len(local_columns.get(cluster, []))
        dof_of[cluster] = max(len(points) - own, 1)
        spread = cluster_score(jacobian[rows], residuals[rows], inverse)
        if not expected:
            meat[np.ix_(spread.columns, spread.columns)] += np.outer(spread.score, spread.score)
        spreads.append(spread)
        variance_of[cluster] = 1.0 if expected else \
            float(residuals[points] @ residuals[points]) / dof_of[cluster]
    prior_information = None
    if external:  # priors from elsewhere: their information as it is
        priors = jacobian[external]
        prior_information = (priors.T @ priors).toarray()
        if not expected:
            meat += prior_information
    # in expectation the clusters' scores and the priors make J^T J = H, and the sandwich
    # H^-1 H H^-1 (its local part too: H_ll^-1 + D V_gg D^T is H^-1's by Schur) is H^-1
    robust = inverse if expected else inverse @ meat @ inverse
    all_local = [c for columns in local_columns.values() for c in columns]
    shared = np.setdiff1d(np.arange(state.size), all_local)
    v_gg = robust[np.ix_(shared, shared)]
    order, carry, blocks = [], [], []  # the local columns, their D rows, their blocks
    start = 0
    for cluster, columns in local_columns.items():
        columns = np.asarray(columns)
        try:
            h_ll_inverse = np.linalg.inv(information[np.ix_(columns, columns)])
        except np.linalg.LinAlgError:
            raise DegenerateGeometry("an image does not determine its own unknowns") from None
        order.append(columns)
        carry.append(-h_ll_inverse @ information[np.ix_(columns, shared)])
        readings = jacobian[readings_of[cluster]][:, columns].toarray()
        known = h_ll_inverse @ readings.T @ readings @ h_ll_inverse
        blocks.append(_LocalCluster(index_of[cluster], slice(start, start + len(columns)),
                                    h_ll_inverse, h_ll_inverse - known, known,
                                    variance_of[cluster], dof_of[cluster]))
        start += len(columns)
    order = np.concatenate(order + [np.zeros(0, int)])
    carry = np.vstack(carry + [np.zeros((0, len(shared)))])  # D: the local unknowns'
    # dependence on the shared ones
    local = _LocalPart(shared, order, carry, blocks)
    scores = _Scores(spreads, local, inverse, expected)
    if expected:
        return JointCovariance(inverse, inverse, scores, prior_information, local)
    out = np.zeros_like(robust)
    out[np.ix_(shared, shared)] = v_gg
    out[np.ix_(order, shared)] = carry @ v_gg
    out[np.ix_(shared, order)] = (carry @ v_gg).T
    local_local = carry @ v_gg @ carry.T  # correlated through the shared unknowns
    for block in blocks:
        local_local[block.places, block.places] += block.noisy * block.variance + block.known
    out[np.ix_(order, order)] = local_local
    return JointCovariance((out + out.T) / 2, inverse, scores, prior_information, local)


def propagated(state: State, joint: JointCovariance, figures, keys: list[str]
               ) -> tuple[np.ndarray, np.ndarray]:
    """Figures derived from the unknowns and their covariance: `figures(state)` (a 1-D
    array), differentiated numerically over the blocks `keys` it depends on."""
    value, gradient = derivatives(state, figures, keys)
    return value, joint.of(gradient)


def derivatives(state: State, figures, keys: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """`figures(state)` (a 1-D array) and its numeric derivatives with respect to every
    unknown (figures, unknowns), over the blocks `keys` it depends on (zero elsewhere)."""
    value = np.asarray(figures(state), float)
    gradient = np.zeros((value.size, state.size))
    for column in state.column_indices(keys):
        change = np.zeros(state.size)
        change[column] = DERIVATIVE_STEP
        up = np.asarray(figures(state.stepped(change)), float)
        down = np.asarray(figures(state.stepped(-change)), float)
        gradient[:, column] = (up - down) / (2 * DERIVATIVE_STEP)
    return value, gradient
