"""Covariances of least-squares fits that stay honest when errors are not independent.

A fit's usual covariance (J^T J)^-1 assumes every residual's error independent of the
others. A detector's errors are not: within one image they share a part (a slight shift
or scale of the whole pattern, from blur, lighting or the lens) that does not average
away over the image's points, so the usual covariance is too small, about twice on the
digital twin. The cluster-robust ("sandwich") covariance lets the residuals of one
image (a cluster) be correlated in any way and only assumes the images independent:
    A (sum_c g_c g_c^T) A,  A = (J^T J)^-1,  g_c = J_c^T r_c,
scaled by G / (G - 1) for G clusters. With independent errors it agrees with the usual
one; it needs many more clusters than parameters of interest. Rows of a prior (a
residual that is a parameter over its assumed spread) carry no data: they enter by
their information J_p^T J_p, not by their one realisation.
"""

from __future__ import annotations

import numpy as np

from core.errors import DegenerateGeometry


def robust_covariance(jacobian, residuals: np.ndarray, clusters: np.ndarray) -> np.ndarray:
    """The cluster-robust covariance of a least-squares fit's parameters.

    jacobian (rows, parameters; dense or scipy sparse) and residuals (rows,) at the
    optimum, both of the whitened residuals the fit minimised; clusters (rows,): an
    integer label per row, rows with one label sharing their errors, -1 for a prior's
    rows."""
    from scipy import sparse

    jac = sparse.csr_matrix(jacobian)
    try:
        inverse = np.linalg.inv((jac.T @ jac).toarray())
    except np.linalg.LinAlgError:
        raise DegenerateGeometry("the data do not determine the fit (singular)") from None
    clusters = np.asarray(clusters)
    data = np.flatnonzero(clusters >= 0)
    labels, index = np.unique(clusters[data], return_inverse=True)
    count = len(labels)
    members = sparse.csr_matrix((residuals[data], (index, data)),
                                shape=(count, jac.shape[0]))  # r of each row, by cluster
    scores = (members @ jac).toarray()  # g_c = J_c^T r_c, one row per cluster
    prior = jac[np.flatnonzero(clusters < 0)]
    meat = scores.T @ scores * (count / max(count - 1, 1)) + (prior.T @ prior).toarray()
    return inverse @ meat @ inverse


def held_covariance(jacobian, residual_changes: list[np.ndarray]) -> np.ndarray:
    """The covariance a fit's parameters take from quantities it holds at their estimates
    (a camera's intrinsics, say), each independent of the others: `residual_changes`
    holds, for each, the change of the residuals at the optimum when it moves by one
    sigma, in the fit's own (whitened) units; the fit's linearization carries it to the
    parameters, dp = -(J^T J)^-1 J^T dr. One evaluation of the residuals each, where
    refitting would cost a whole fit."""
    from scipy import sparse

    jac = sparse.csr_matrix(jacobian)
    try:
        inverse = np.linalg.inv((jac.T @ jac).toarray())
    except np.linalg.LinAlgError:
        raise DegenerateGeometry("the data do not determine the fit (singular)") from None
    out = np.zeros((jac.shape[1], jac.shape[1]))
    for change in residual_changes:
        shift = -inverse @ (jac.T @ change)
        out += np.outer(shift, shift)
    return out
