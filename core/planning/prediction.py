"""What a planned acquisition will measure, before a single image is taken: every figure a
calibration of its images would write, with the one-sigma it would have, and where each
figure's variance comes from.

The planned frames' points are projected through the expected rig without noise (no
rendering: `core.twin.projected`), and put into the joint adjustment exactly as the
calibration of their images will be (`core.procedures.adjustment.assembly`): the same
unknowns, the same priors (a section given, the calibration so far, enters with its
covariance), the corner noise of each noise group and the readings' noise as given.
At the expected solution (the noise-free points fitted at those noises, which the start
from the true values reaches in a step or two) the covariance is taken in expectation
(`covariance(..., expected=True)`): H^-1, each figure widened for the degrees of freedom
its calibration will have, as the calibration widens it. The sections are written as
the joint adjustment writes them (`core.pipeline.joint.rewritten`), and their
one-sigmas read by name (`core.planning.sigmas`).

The budget of a figure splits its variance g^T H^-1 g into the parts of the chain whose
rows of the Jacobian make the information H = sum_k H_k: each camera's intrinsics
views, the rig shots, the register shots, each sweep, the localized positions' frames
(each position's own), the readings' prior and each section given from elsewhere. Part
k's share g^T H^-1 H_k H^-1 g is never negative, the shares sum to the variance, and
giving part k a fraction e more weight (more of its frames, or less noise) takes about
e times its share off the variance (the derivative of the variance along H_k).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from core.calibration.document import Calibration
from core.calibration.offset import OffsetCheck
from core.detection.images import Detection
from core.formats.imageset import Frame, ImageSet
from core.geometry.kinematics import miss_distance_mm, skew_angle_deg
from core.messages import say
from core.planning.noises import Noises
from core.planning.sigmas import Sigma, sigmas
from core.procedures.adjustment.assembly import (
    MOVED_MAIN,
    PAN,
    TILT,
    Assembled,
    assemble,
    intrinsics_key,
    pose_key,
)
from core.procedures.adjustment.figures import JointFigures
from core.procedures.adjustment.parameters import POSE
from core.procedures.adjustment.problem import prior_difference
from core.procedures.adjustment.solver import Solution

# the parts of the chain, in words a front end may translate (`core.messages.say`)
READINGS_PART = say("turntable readings")
VIEWS_PART = "'s intrinsics views"  # after a camera's name: its part of the chain
WRITTEN_QUANTILE = 0.95  # a requirement is met where the σ the calibration will write is
# within it 19 times in 20 (`Prediction.written_at_most`)
ROLE_PARTS = {"rig": say("rig shots"), "register": say("register shots"),
              "axis-pan": say("pan sweep"), "axis-tilt": say("tilt sweep"),
              "offset": say("offset sweep"), "offset-verify": say("sweep after the move")}


@dataclass(frozen=True)
class Share:
    """One part of the chain's share of a figure's variance: `variance` in the figure's
    unit squared, `fraction` of the whole."""

    part: str
    variance: float
    fraction: float


@dataclass
class Prediction:
    """A plan's predicted calibration (its expected values and the one-sigmas predicted),
    those one-sigmas by name (`core.planning.sigmas`), and the adjustment it was
    predicted from (for the budgets)."""

    calibration: Calibration
    sigmas: dict[str, Sigma]
    figures: JointFigures
    solution: Solution

    @property
    def inverse_information(self) -> np.ndarray:
        """H^-1, taken once: the covariance in expectation is H^-1 itself
        (`covariance(..., expected=True)`), unwidened (a solve of H for each figure took
        15 s on the largest `full` plan, against its 6 s prediction)."""
        return self.figures.covariance.matrix

    def budget(self, name: str) -> list[Share]:
        """Where figure `name`'s variance comes from, the largest share first."""
        return figure_budget(self, name)

    def degrees_of_freedom(self, name: str) -> float:
        """The effective degrees of freedom ν of the σ the calibration will write for
        figure `name` (the one its σ is widened for, `core.procedures.adjustment.
        covariance`): read back from the widening ν / (ν - 2), the predicted variance
        over the model's; infinite where it is not widened."""
        rows = _gradient_rows(self.figures, name)
        model = float(np.sum(rows * (rows @ self.inverse_information)))
        widening = self.sigmas[name].value ** 2 / model
        return 2 * widening / (widening - 1) if widening > 1 + 1e-9 else float("inf")

    def written_at_most(self, name: str, share: float = WRITTEN_QUANTILE) -> float:
        """The σ of figure `name` that the calibration will write at most, `share` of the
        time: its written σ is an estimate, spread as sqrt(χ²_ν / ν) times the
        predicted one (ν: `degrees_of_freedom`)."""
        from scipy.stats import chi2

        dof = self.degrees_of_freedom(name)
        spread = 1.0 if np.isinf(dof) else float(np.sqrt(chi2.ppf(share, dof) / dof))
        return self.sigmas[name].value * spread


def predict(imageset: ImageSet, frames: list[tuple[Frame, Detection]],
            expected: Calibration, noises: Noises, given: frozenset[str] = frozenset()
            ) -> Prediction:
    """The calibration that the images of `frames` (their detections: the points as the
    expected rig shows them) would give, with the one-sigma of every figure.
    `expected`: the rig's sections at their expected values (the twin's truth, or the
    calibration so far); those whose addresses are in `given` are not calibrated from
    these frames but enter as they are, with their covariance as a prior."""
    from core.procedures.adjustment.covariance import covariance
    from core.procedures.adjustment.solver import least_squares

    computed = {s.address for s in expected.sections()} - set(given)
    assembled = assemble(imageset, frames, expected, computed)
    problem = assembled.problem
    noise_px = {o.noise_group: noises.of(o.noise_group) for o in problem.observations}
    state, evaluation = least_squares(problem, assembled.start, noise_px, noises.reading_deg)
    information = evaluation.information().toarray()
    solution = Solution(state, evaluation, noise_px, noises.reading_deg, information)
    figures = JointFigures(assembled, state, covariance(problem, solution, expected=True))
    calibration = written(expected, computed, figures, solution, frames)
    return Prediction(calibration, sigmas(calibration), figures, solution)


def written(expected: Calibration, computed: set[str], figures: JointFigures,
            solution: Solution, frames: list[tuple[Frame, Detection]]) -> Calibration:
    """The calibration that the joint adjustment writes from `figures` at `solution` (of
    `frames`): `expected`'s sections whose addresses are in `computed` written again
    (`core.pipeline.joint.rewritten`), the others as they are. Where the frames have a
    sweep after the move and the offset section no check to write its distance into (the
    twin's truth), one is added."""
    from core.pipeline.joint import rewritten

    offset = expected.offset
    verify = sum(f.role == "offset-verify" for f, _ in frames)
    if offset is not None and offset.verification is None and verify:
        expected = expected.with_results([replace(offset, verification=OffsetCheck(
            verify, np.zeros(3)))])
    sections = []
    for section in expected.sections():
        if section.address in computed:
            stamp = {"provenance": section.provenance, "validity": section.validity}
            section = rewritten(section, figures, solution, frames, {}, {}, solution.state,
                                stamp)
        sections.append(section)
    return Calibration().with_results(sections)


# --- the budget ---------------------------------------------------------------------------

def figure_budget(prediction: Prediction, name: str) -> list[Share]:
    """The shares of figure `name`'s predicted variance (see the module), scaled to its
    one-sigma as predicted (which widens the model's variance for the figure's degrees
    of freedom), the largest first; KeyError for a figure the plan does not predict."""
    sigma = prediction.sigmas[name]
    figures = prediction.figures
    rows = _gradient_rows(figures, name)
    solved = prediction.inverse_information @ rows.T  # H^-1 g, per row
    shares = _part_information(figures.assembled, prediction.solution, solved)
    total = sum(shares.values())
    scale = sigma.value ** 2 / total if total > 0 else 0.0
    return sorted((Share(part, value * scale, value / total if total > 0 else 0.0)
                   for part, value in shares.items()), key=lambda s: -s.variance)


def _part_information(assembled: Assembled, solution: Solution, solved: np.ndarray
                      ) -> dict[str, float]:
    """Each part's sum over the figure's rows of u^T H_k u, u = H^-1 g (`solved`,
    unknowns x rows)."""
    evaluation = solution.evaluation
    shares: dict[str, float] = {}
    for observation, (columns, gram) in zip(assembled.problem.observations,
                                            evaluation.grams(), strict=True):
        part = _part(assembled, observation)
        u = solved[columns]
        shares[part] = shares.get(part, 0.0) + float(np.sum(u * (gram @ u)))
    jacobian = evaluation.jacobian
    problem = assembled.problem
    row = evaluation.prior_rows.start
    for prior in problem.priors:
        rows = jacobian[row:row + len(prior.whitener)]
        part = say("given {keys}", keys=", ".join(prior.keys))
        value = rows @ solved
        shares[part] = shares.get(part, 0.0) + float(np.sum(value ** 2))
        row += len(prior.whitener)
    readings = jacobian[evaluation.reading_rows] @ solved
    if readings.size:
        shares[READINGS_PART] = float(np.sum(readings ** 2))
    return shares


def _part(assembled: Assembled, observation) -> str:
    """The part of the chain an observation's rows belong to."""
    frame = assembled.frames[observation.image]
    camera = frame.camera
    if frame.role == "intrinsics":
        return say("{camera}'s intrinsics views", camera=camera)
    if frame.role == "localize":
        return say("{position}'s frames", position=frame.position)
    return ROLE_PARTS.get(frame.role, frame.role)


def _gradient_rows(figures: JointFigures, name: str) -> np.ndarray:
    """The derivatives (rows, unknowns) of the coordinates whose variances make figure
    `name`'s (a total angle or length: several), at the solution, in the figure's unit
    (a pose's rotation and an axis's direction in degrees)."""
    rows = _rows_in_own_unit(figures, name)
    turned = name.endswith("rotation_deg") or name.endswith("direction_deg")
    return np.degrees(rows) if turned else rows


def _rows_in_own_unit(figures: JointFigures, name: str) -> np.ndarray:
    """`_gradient_rows` in the unit of the coordinates' own change (rad for a rotation's
    and a direction's)."""
    section, *rest = name.split(".")
    state = figures.state
    if section == "intrinsics":
        camera, parameter = rest
        key = intrinsics_key(camera)
        place = {"fx": (0, 0), "fy": (1, 1), "cx": (0, 2), "cy": (1, 2)}[parameter]
        return figures.gradient(lambda s: [s[key].model.camera_matrix[place]], [key])
    if section in ("rig", "registration"):
        camera, part = rest
        key = pose_key(camera)
        nominal = state[key]
        picked = slice(0, 3) if part.startswith("rotation") else slice(3, 6)
        return figures.gradient(lambda s: prior_difference(POSE, s[key], nominal)[picked],
                                [key])
    if section in ("axes", "axes_in_reference") and rest[0] in ("pan", "tilt"):
        key = PAN if rest[0] == "pan" else TILT
        _, change, keys = figures.axis_change(key, in_main=section == "axes")
        picked = slice(0, 2) if rest[1].startswith("direction") else slice(2, 4)
        return figures.gradient(lambda s: change(s)[picked], keys)
    if section == "axes":
        column = 0 if rest[0] == "skew_deg" else 1
        return figures.gradient(lambda s: [
            (skew_angle_deg, miss_distance_mm)[column](s[PAN], s[TILT])], [PAN, TILT])
    if section == "offset":
        moved = rest[0] == "after_move_mm"
        column = 1 if rest[0] == "azimuth_deg" else 0
        if moved and MOVED_MAIN not in state:
            raise KeyError(name)
        return figures.gradient(lambda s: [figures.offset_at(s, moved)[column]],
                                figures.offset_keys(moved))
    if section == "positions":
        position = rest[0].removesuffix("_mm")
        centroid = figures.centroid(position)
        return figures.gradient(lambda s: figures.positions_at(s, {position: centroid})[
            position], [f"target {position}"] + figures.main_keys())
    raise KeyError(name)

