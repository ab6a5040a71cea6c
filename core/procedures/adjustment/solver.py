"""Solving the joint adjustment: Levenberg-Marquardt over its sparse normal equations
(with Huber's weights, re-weighted at every step), in rounds that estimate the corner
noise of each camera (of each kind of target it sees, in each role) and the turntable
readings' noise from the data (`core.procedures.noise`: variance components), until
they settle.

The noises set the weights of the kinds of evidence (pixels of different cameras,
readings); estimating them is what makes the fit the maximum-likelihood one.

Every evaluation of the problem passes the caller's checkpoint first
(`core.procedures.checkpoints`): the job running the fit may stop it there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.errors import DegenerateGeometry
from core.procedures.adjustment.parameters import State
from core.procedures.adjustment.problem import Evaluation, JointProblem
from core.procedures.checkpoints import Checkpoint, checked
from core.procedures.noise import (
    FIRST_NOISE_PX,
    FIRST_READING_NOISE_DEG,
    NOISE_ROUNDS,
    SETTLED,
    ReadingNoise,
    noise_factor,
)

MAX_STEPS = 100
FIRST_DAMPING = 1e-8  # of the information's diagonal: a Gauss-Newton step, nearly; more
# would cut the steps short along the weakly determined directions
CONVERGED_CHI2 = 1e-4  # a step that lowers the cost (χ²) by less moved the unknowns by
# about 1 % of their σ or less: converged


@dataclass
class Solution:
    """The adjusted state, its evaluation, the noises it ended with (px by noise group, and
    the readings' in deg), and its information matrix J^T J (dense)."""

    state: State
    evaluation: Evaluation
    noise_px: dict[str, float]
    reading_noise_deg: float
    information: np.ndarray


def least_squares(problem: JointProblem, state: State, noise_px: dict[str, float],
                  reading_noise_deg: float, checkpoint: Checkpoint | None = None
                  ) -> tuple[State, Evaluation]:
    """Levenberg-Marquardt from `state` at fixed noises; the state and its evaluation."""
    from scipy import sparse
    from scipy.sparse.linalg import spsolve

    evaluate = checked(problem.evaluate, checkpoint)
    evaluation = evaluate(state, noise_px, reading_noise_deg)
    damping = FIRST_DAMPING
    for _ in range(MAX_STEPS):
        jacobian = evaluation.jacobian
        information = evaluation.information().tocsc()
        gradient = jacobian.T @ evaluation.residuals
        scale = np.maximum(information.diagonal(), 1e-12)
        while True:
            system = information + sparse.diags(damping * scale)
            step = -spsolve(system, gradient)
            if not np.all(np.isfinite(step)):
                raise singular_equations()
            candidate = state.stepped(step)
            trial = evaluate(candidate, noise_px, reading_noise_deg)  # with its Jacobian:
            # nearly every step is taken, and then it is the next step's
            if trial.robust_cost <= evaluation.robust_cost:
                break
            damping *= 4
            if damping > 1e12:
                return state, evaluation
        decrease = evaluation.robust_cost - trial.robust_cost
        state, evaluation = candidate, trial
        damping = max(damping / 10, 1e-15)
        if decrease <= CONVERGED_CHI2:
            break
    return state, evaluation


def adjust(problem: JointProblem, state: State, reading_noise_deg: float | None = None,
           after: Solution | None = None, checkpoint: Checkpoint | None = None) -> Solution:
    """The adjustment with the noises estimated: the corner noise of each noise group of
    the observations (`Observation.noise_group`), and the readings' noise unless
    given; their estimates start from those of `after` (a solution of nearly the same
    problem) when given. `checkpoint` is passed before every evaluation."""
    groups = list(dict.fromkeys(o.noise_group for o in problem.observations))
    earlier = after.noise_px if after is not None else {}
    noise = {group: earlier.get(group, FIRST_NOISE_PX) for group in groups}
    reading = ReadingNoise(len(problem.readings), reading_noise_deg,
                           after.reading_noise_deg if after is not None
                           else FIRST_READING_NOISE_DEG)
    for _ in range(NOISE_ROUNDS):
        state, evaluation = least_squares(problem, state, noise, reading.value, checkpoint)
        inverse = inverse_information(_dense_information(evaluation))
        new_noise = corner_noises(problem, evaluation, inverse, noise)
        if problem.readings:
            columns = state.column_indices(problem.readings)
            reading.update(np.concatenate([np.ravel(state[key]) for key in problem.readings]),
                           np.diag(inverse)[columns])
        settled = reading.settled and all(abs(new_noise[g] / noise[g] - 1) < SETTLED
                                          for g in groups)
        noise = new_noise
        if settled:
            break
    state, evaluation = least_squares(problem, state, noise, reading.value, checkpoint)
    return Solution(state, evaluation, noise, reading.value, _dense_information(evaluation))


def _dense_information(evaluation: Evaluation) -> np.ndarray:
    return evaluation.information().toarray()


def singular_equations() -> DegenerateGeometry:
    """The error of an adjustment whose equations do not determine every unknown."""
    return DegenerateGeometry("the joint adjustment's equations are singular: the images "
                              "do not determine every unknown")


def inverse_information(information: np.ndarray) -> np.ndarray:
    """H^-1 of the adjustment's information (dense); DegenerateGeometry when singular."""
    try:
        return np.linalg.inv(information)
    except np.linalg.LinAlgError:
        raise singular_equations() from None


def corner_noises(problem: JointProblem, evaluation: Evaluation, inverse: np.ndarray,
                  noise_px: dict[str, float]) -> dict[str, float]:
    """Each noise group's corner noise (px, per coordinate) re-estimated from the
    residuals at the solution of `noise_px`, as a variance component; `inverse`: the
    inverse of the information. Down-weighted points count by their weight."""
    residuals = evaluation.residuals
    groups: dict[str, list] = {camera: [] for camera in noise_px}
    weights: dict[str, float] = dict.fromkeys(noise_px, 0.0)
    determined: dict[str, float] = dict.fromkeys(noise_px, 0.0)
    for observation, rows, point, (columns, gram) in zip(
            problem.observations, evaluation.observation_rows, evaluation.point_weights,
            evaluation.grams(), strict=True):
        group = observation.noise_group
        groups[group].append(np.arange(rows.start, rows.stop))
        weights[group] += 2 * float(np.sum(point))
        # tr(H^-1 J_o^T J_o), the observation's part of `determined_share` of its group
        determined[group] += float(np.sum(inverse[np.ix_(columns, columns)] * gram))
    out = {}
    for camera, parts in groups.items():
        if not parts:
            raise DegenerateGeometry(f"no point of {camera} is left to fit")
        rows = np.concatenate(parts)
        factor = noise_factor(float(residuals[rows] @ residuals[rows]), weights[camera],
                              determined[camera])
        out[camera] = max(noise_px[camera] * factor, 1e-6)
    return out
