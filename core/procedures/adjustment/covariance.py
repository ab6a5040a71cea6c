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
those ("local" unknowns) the covariance is the usual one given the shared unknowns,
scaled by its image's own residual variance, plus what the shared unknowns' uncertainty
carries into them:
    V_ll = H_ll^-1 s_c^2 + D V_gg D^T,  V_lg = D V_gg,  D = -H_ll^-1 H_lg.

Derived figures (a distance, an axis in another frame, a position) take their
covariance by propagation: the numeric Jacobian of the figure with respect to the
unknowns it depends on, G V G^T.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from core.errors import DegenerateGeometry
from core.procedures.adjustment.parameters import State
from core.procedures.adjustment.problem import JointProblem
from core.procedures.adjustment.solver import Solution, inverse_information
from core.procedures.checkpoints import Checkpoint, checked

DERIVATIVE_STEP = 1e-6  # rad, mm, px, deg: the unknowns' changes for numeric derivatives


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


def _cluster_score(jacobian, residuals: np.ndarray, inverse: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """One cluster's score J_c^T (I - H_cc)^-1/2 r_c over the columns its rows touch
    (those columns, the score), H_cc = J_c H^-1 J_c^T its leverage ("CR2", Bell and
    McCaffrey): an image that weighs much in what it and the others share has residuals
    that the fit pulled towards itself, and its bare score J_c^T r_c undercounts their
    spread. Directions the cluster fits alone (its local unknowns, leverage near 1) carry
    no residual and are left as they are."""
    columns = np.unique(jacobian.indices)
    part = jacobian[:, columns].toarray()
    leverage = part @ inverse[np.ix_(columns, columns)] @ part.T
    values, vectors = np.linalg.eigh((leverage + leverage.T) / 2)
    stretch = np.where(values < LEVERAGE_CAP, 1 / np.sqrt(np.clip(1 - values, 1e-12, None)),
                       1.0)
    adjusted = vectors @ (stretch * (vectors.T @ residuals))
    return columns, part.T @ adjusted


def covariance(problem: JointProblem, solution: Solution,
               checkpoint: Checkpoint | None = None) -> np.ndarray:
    """The covariance of every unknown (the blocks' changes, in their own units);
    `checkpoint` is passed before each image's score (`core.procedures.checkpoints`)."""
    state, evaluation = solution.state, solution.evaluation
    information = solution.information
    inverse = inverse_information(information)
    jacobian, residuals = evaluation.jacobian, evaluation.residuals
    local = local_blocks(problem)
    local_columns = defaultdict(list)  # cluster: the columns of its local unknowns
    for key, cluster in local.items():
        local_columns[cluster] += list(state.column_indices([key]))
    rows_of = defaultdict(list)
    for observation, rows in zip(problem.observations, evaluation.observation_rows,
                                 strict=True):
        rows_of[observation.cluster].append(np.arange(rows.start, rows.stop))
    external = list(range(evaluation.prior_rows.start, evaluation.prior_rows.stop))
    row = evaluation.reading_rows.start
    for key in problem.readings:  # a shot's reading prior is random with its images
        size = state.sizes[key]
        if key in local:
            rows_of[local[key]].append(np.arange(row, row + size))
        else:
            external += range(row, row + size)
        row += size
    meat = np.zeros_like(information)
    variance_of = {}
    cluster_score = checked(_cluster_score, checkpoint)
    for cluster in sorted(rows_of):
        rows = np.concatenate(rows_of[cluster])
        own = len(local_columns.get(cluster, []))
        dof = max(len(rows) - own, 1)
        columns, score = cluster_score(jacobian[rows], residuals[rows], inverse)
        meat[np.ix_(columns, columns)] += np.outer(score, score)
        variance_of[cluster] = float(residuals[rows] @ residuals[rows]) / dof
    if external:  # priors from elsewhere: their information as it is
        priors = jacobian[external]
        meat += (priors.T @ priors).toarray()
    robust = inverse @ meat @ inverse
    all_local = sorted(c for columns in local_columns.values() for c in columns)
    if not all_local:
        return (robust + robust.T) / 2
    shared = np.setdiff1d(np.arange(state.size), all_local)
    v_gg = robust[np.ix_(shared, shared)]
    order, carry, own = [], [], []  # the local columns, their D rows, their H_ll^-1 s^2
    for cluster, columns in local_columns.items():
        columns = np.asarray(columns)
        try:
            h_ll_inverse = np.linalg.inv(information[np.ix_(columns, columns)])
        except np.linalg.LinAlgError:
            raise DegenerateGeometry("an image does not determine its own unknowns") from None
        order.append(columns)
        carry.append(-h_ll_inverse @ information[np.ix_(columns, shared)])
        own.append(h_ll_inverse * variance_of[cluster])
    order = np.concatenate(order)
    carry = np.vstack(carry)  # D, every local unknown's dependence on the shared ones
    out = np.zeros_like(robust)
    out[np.ix_(shared, shared)] = v_gg
    out[np.ix_(order, shared)] = carry @ v_gg
    out[np.ix_(shared, order)] = (carry @ v_gg).T
    local_local = carry @ v_gg @ carry.T  # correlated through the shared unknowns
    start = 0
    for block in own:
        size = len(block)
        local_local[start:start + size, start:start + size] += block
        start += size
    out[np.ix_(order, order)] = local_local
    return (out + out.T) / 2


def propagated(state: State, covariance_matrix: np.ndarray, figures, keys: list[str]
               ) -> tuple[np.ndarray, np.ndarray]:
    """Figures derived from the unknowns and their covariance: `figures(state)` (a 1-D
    array), differentiated numerically over the blocks `keys` it depends on."""
    value = np.asarray(figures(state), float)
    columns = state.column_indices(keys)
    gradient = np.zeros((value.size, state.size))
    for column in columns:
        change = np.zeros(state.size)
        change[column] = DERIVATIVE_STEP
        up = np.asarray(figures(state.stepped(change)), float)
        down = np.asarray(figures(state.stepped(-change)), float)
        gradient[:, column] = (up - down) / (2 * DERIVATIVE_STEP)
    picked = gradient[:, columns]
    spread = picked @ covariance_matrix[np.ix_(columns, columns)] @ picked.T
    return value, (spread + spread.T) / 2
