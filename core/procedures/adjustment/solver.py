"""Solving the joint adjustment: Levenberg-Marquardt over its sparse normal equations
(with Huber's weights, re-weighted at every step), in a loop that estimates the corner
noise of each camera and the turntable readings' noise from the data.

The noises set the weights of the kinds of evidence (pixels of different cameras,
readings); estimating them is what makes the fit the maximum-likelihood one. They are
estimated as variance components (Förstner): a group's noise squared is its residuals'
squares over its redundancy, the number of its rows less the share of the unknowns they
determine, tr(H^-1 H_group). That has the fixed point of EM but reaches it in a few
rounds even where the images say little about the readings (EM then crawls and stops
near its start). The readings' noise is estimated only with enough shots and redundancy
to judge it by (`SHOTS_TO_ESTIMATE_READING_NOISE`, `REDUNDANCY_TO_ESTIMATE`), and never
below `READING_NOISE_FLOOR_DEG`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.errors import DegenerateGeometry
from core.procedures.adjustment.parameters import State
from core.procedures.adjustment.problem import Evaluation, JointProblem

READING_NOISE_FLOOR_DEG = 1e-5
FIRST_READING_NOISE_DEG = 0.005
FIRST_NOISE_PX = 0.1
SHOTS_TO_ESTIMATE_READING_NOISE = 8
REDUNDANCY_TO_ESTIMATE = 2.0  # rows' worth of redundancy a noise is estimated from
NOISE_ROUNDS, NOISE_SETTLED = 12, 0.01  # the noises changed by less than this share: done
MAX_STEPS = 100
CONVERGED = 1e-10  # relative decrease of the cost below which a step changes nothing


@dataclass
class Solution:
    """The adjusted state, its evaluation, the noises it ended with (px by camera, and
    the readings' in deg), and its information matrix J^T J (dense)."""

    state: State
    evaluation: Evaluation
    noise_px: dict[str, float]
    reading_noise_deg: float
    information: np.ndarray


def least_squares(problem: JointProblem, state: State, noise_px: dict[str, float],
                  reading_noise_deg: float) -> tuple[State, Evaluation]:
    """Levenberg-Marquardt from `state` at fixed noises; the state and its evaluation."""
    from scipy import sparse
    from scipy.sparse.linalg import spsolve

    evaluation = problem.evaluate(state, noise_px, reading_noise_deg)
    damping = 1e-4
    for _ in range(MAX_STEPS):
        jacobian = evaluation.jacobian
        information = (jacobian.T @ jacobian).tocsc()
        gradient = jacobian.T @ evaluation.residuals
        scale = np.maximum(information.diagonal(), 1e-12)
        while True:
            system = information + sparse.diags(damping * scale)
            step = -spsolve(system, gradient)
            if not np.all(np.isfinite(step)):
                raise DegenerateGeometry("the joint adjustment's equations are singular: "
                                         "the images do not determine every unknown")
            candidate = state.stepped(step)
            trial = problem.evaluate(candidate, noise_px, reading_noise_deg)
            if trial.robust_cost <= evaluation.robust_cost:
                break
            damping *= 4
            if damping > 1e12:
                return state, evaluation
        decrease = evaluation.robust_cost - trial.robust_cost
        state, evaluation = candidate, trial
        damping = max(damping / 3, 1e-12)
        if decrease <= CONVERGED * max(evaluation.robust_cost, 1e-30):
            break
    return state, evaluation


def adjust(problem: JointProblem, state: State, cameras: list[str],
           reading_noise_deg: float | None = None) -> Solution:
    """The adjustment with the noises estimated: the corner noise of each camera in
    `cameras` (intrinsics block keys), and the readings' noise unless given."""
    noise = {camera: FIRST_NOISE_PX for camera in cameras}
    estimate_reading = (reading_noise_deg is None
                        and len(problem.readings) >= SHOTS_TO_ESTIMATE_READING_NOISE)
    reading = FIRST_READING_NOISE_DEG if reading_noise_deg is None else reading_noise_deg
    reading = max(reading, READING_NOISE_FLOOR_DEG)
    tried: list[tuple[float, float]] = []  # (log reading noise, log of its factor)
    for _ in range(NOISE_ROUNDS):
        state, evaluation = least_squares(problem, state, noise, reading)
        new_noise, factor = variance_components(problem, state, evaluation, noise, reading)
        new_reading = _next_reading_noise(reading, factor, tried) if estimate_reading \
            else reading
        settled = (abs(new_reading / reading - 1) < NOISE_SETTLED
                   and all(abs(new_noise[c] / noise[c] - 1) < NOISE_SETTLED for c in cameras))
        noise, reading = new_noise, new_reading
        if settled:
            break
    state, evaluation = least_squares(problem, state, noise, reading)
    return Solution(state, evaluation, noise, reading, _dense_information(evaluation))


def _dense_information(evaluation: Evaluation) -> np.ndarray:
    jacobian = evaluation.jacobian
    return (jacobian.T @ jacobian).toarray()


def variance_components(problem: JointProblem, state: State, evaluation: Evaluation,
                        noise_px: dict[str, float], reading_noise_deg: float
                        ) -> tuple[dict[str, float], float]:
    """The noises re-estimated from the residuals at the solution of `noise_px` and
    `reading_noise_deg`: each camera's corner noise (px, per coordinate), and the factor
    on the readings' noise. A group with too little redundancy keeps its noise (factor
    1)."""
    information = _dense_information(evaluation)
    try:
        inverse = np.linalg.inv(information)
    except np.linalg.LinAlgError:
        raise DegenerateGeometry("the joint adjustment's equations are singular: the images "
                                 "do not determine every unknown") from None
    jacobian, residuals = evaluation.jacobian, evaluation.residuals
    groups: dict[str, list[np.ndarray]] = {camera: [] for camera in noise_px}
    for observation, rows in zip(problem.observations, evaluation.observation_rows,
                                 strict=True):
        groups[observation.camera].append(np.arange(rows.start, rows.stop))
    out = {}
    for camera, parts in groups.items():
        if not parts:
            raise DegenerateGeometry(f"no point of camera {camera} is left to fit")
        out[camera] = max(noise_px[camera] * _scale(np.concatenate(parts), jacobian,
                                                    residuals, inverse, evaluation), 1e-6)
    rows = np.arange(evaluation.reading_rows.start, evaluation.reading_rows.stop)
    return out, _scale(rows, jacobian, residuals, inverse, evaluation)


def _next_reading_noise(reading_deg: float, factor: float,
                        tried: list[tuple[float, float]]) -> float:
    """The readings' noise for the next round. The plain update (times `factor`) crawls
    where the images say little about the readings, so from the second round on it is a
    secant step on log(factor) = 0 over the last two rounds (at most a factor e)."""
    here = (float(np.log(reading_deg)), float(np.log(factor)))
    tried.append(here)
    step = here[1]
    if len(tried) >= 2:
        (s0, g0), (s1, g1) = tried[-2], tried[-1]
        if abs(g1 - g0) > 1e-12 and abs(s1 - s0) > 1e-12:
            step = -g1 * (s1 - s0) / (g1 - g0)
    step = float(np.clip(step, -1.0, 1.0))
    return max(float(np.exp(here[0] + step)), READING_NOISE_FLOOR_DEG)


def _scale(rows: np.ndarray, jacobian, residuals: np.ndarray, inverse: np.ndarray,
           evaluation: Evaluation) -> float:
    """The factor on a group's noise: sqrt(its whitened squares over its redundancy), 1
    where it has too little redundancy. Down-weighted points count by their weight."""
    if len(rows) == 0:
        return 1.0
    part = jacobian[rows]
    determined = float(np.sum(inverse * (part.T @ part).toarray()))
    weights = _row_weights(rows, evaluation)
    redundancy = float(np.sum(weights)) - determined
    if redundancy < REDUNDANCY_TO_ESTIMATE:
        return 1.0
    squares = float(residuals[rows] @ residuals[rows])
    return float(np.sqrt(squares / redundancy))


def _row_weights(rows: np.ndarray, evaluation: Evaluation) -> np.ndarray:
    """Huber's weight of every row in `rows` (1 for rows of priors)."""
    weights = np.ones(evaluation.residuals.size)
    for observation_rows, point in zip(evaluation.observation_rows, evaluation.point_weights,
                                       strict=True):
        weights[observation_rows] = np.repeat(point, 2)
    return weights[rows]
