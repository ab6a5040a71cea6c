"""Estimating the noises that weigh a fit's evidence: the turntable readings' noise (deg)
and a camera's corner noise (px), from the residuals at the fit's solution.

Both are variance components (Förstner): a group's noise squared is the sum of its
whitened residuals' squares over its redundancy, the number of its rows less the share
of the unknowns they determine, tr(H^-1 H_group) (for a shot's reading error, whose
prior is its only row, that share is its posterior variance over the prior's). This has
the fixed point of EM (mean of the errors' squares plus their posterior variances) but
reaches it in a few rounds even where the images say little about the readings, where
EM crawls and stops near its start; a secant step on the log of the factor makes the
readings' estimate settle in three or four rounds.

A noise is estimated only where the data can judge it: the readings' from
`SHOTS_TO_ESTIMATE_READING_NOISE` shots on, any group's only with at least
`REDUNDANCY_TO_ESTIMATE` rows' worth of redundancy; the readings' never goes below
`READING_NOISE_FLOOR_DEG` (readings taken as exact).

The fits of core/procedures count their degrees of freedom here: `redundancy` (rows less
the unknowns they determine), with `determined_share` where priors take part of them.
"""

from __future__ import annotations

import numpy as np

READING_NOISE_FLOOR_DEG = 1e-5
FIRST_NOISE_PX = 0.1  # the start of a camera's corner noise estimate (px, per coordinate)
FIRST_READING_NOISE_DEG = 0.005  # the start of its estimate (seed 000's turntable: < 0.005)
SHOTS_TO_ESTIMATE_READING_NOISE = 8  # fewer: too few errors to judge their spread
REDUNDANCY_TO_ESTIMATE = 2.0
SETTLED = 0.01  # a noise that changed by less than this share has settled
NOISE_ROUNDS = 12  # at most this many fits, each weighed with the noises of the one before
LARGEST_STEP = 1.0  # of the log of the readings' noise, in one round (a factor e)


def redundancy(rows: float, determined: float) -> float:
    """A group's degrees of freedom: its rows (residuals) less the share of the unknowns
    they determine; for rows that alone determine every unknown, that share is the count
    of the unknowns (the usual rows - parameters)."""
    return float(rows - determined)


def determined_share(inverse_information: np.ndarray, group_jacobian) -> float:
    """The share of the unknowns a group of rows determines, tr(H^-1 J_g^T J_g): H the
    information of the whole fit (J^T J, whitened), J_g the group's rows of J (dense or
    scipy sparse). Over all groups it sums to the count of the unknowns; a prior's rows
    take their part of it, so that the corners are not charged for what a prior fixes."""
    gram = group_jacobian.T @ group_jacobian
    if hasattr(gram, "tocoo"):  # sparse: over its entries, never the dense square
        gram = gram.tocoo()
        return float(inverse_information[gram.row, gram.col] @ gram.data)
    return float(np.sum(inverse_information * np.asarray(gram)))


def noise_factor(whitened_squares: float, rows: float, determined: float) -> float:
    """The factor on a group's noise: sqrt(its whitened squares / its redundancy),
    1 where its redundancy is too small to tell."""
    left = redundancy(rows, determined)
    if left < REDUNDANCY_TO_ESTIMATE:
        return 1.0
    return float(np.sqrt(whitened_squares / left))


class ReadingNoise:
    """The readings' noise over a fit's rounds: `value` (deg) to weigh the next round
    with, `update` after each round from the shots' fitted reading errors and their
    posterior variances. Fixed at `given` (floored) when given, or with too few shots;
    its estimate starts from `first` (deg: an earlier fit's, say)."""

    def __init__(self, shots: int, given: float | None = None,
                 first: float = FIRST_READING_NOISE_DEG):
        self.estimating = given is None and shots >= SHOTS_TO_ESTIMATE_READING_NOISE
        self.value = max(first if given is None else given, READING_NOISE_FLOOR_DEG)
        self._tried: list[tuple[float, float]] = []  # (log noise, log factor)
        self.settled = not self.estimating

    def update(self, errors_deg: np.ndarray, posterior_variances_deg2: np.ndarray) -> float:
        """The noise for the next round, from this round's reading errors (deg) and their
        posterior variances (deg², the diagonal of the inverse information)."""
        if not self.estimating:
            return self.value
        errors = np.ravel(errors_deg)
        variance = self.value ** 2
        factor = noise_factor(float(errors @ errors) / variance, errors.size,
                              float(np.sum(posterior_variances_deg2)) / variance)
        here = (float(np.log(self.value)), float(np.log(factor)))
        self._tried.append(here)
        step = here[1]
        if len(self._tried) >= 2:
            (s0, g0), (s1, g1) = self._tried[-2:]
            if abs(g1 - g0) > 1e-12 and abs(s1 - s0) > 1e-12:
                step = -g1 * (s1 - s0) / (g1 - g0)
        step = float(np.clip(step, -LARGEST_STEP, LARGEST_STEP))
        new = max(float(np.exp(here[0] + step)), READING_NOISE_FLOOR_DEG)
        self.settled = abs(new / self.value - 1) < SETTLED
        self.value = new
        return new
