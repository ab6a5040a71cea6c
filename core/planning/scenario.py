"""A plan of the twin's scenarios: its choices predicted on a rig (`predict_scenario`),
and the plan file `rotvis plan chain -o` writes and `rotvis simulate --plan` shoots.

The plan file (YAML):

    rotvis_plan: 1
    scenario: full
    seed: 0
    choices: {intrinsics_views: 8, shots_per_position: 8, ...}   # PlanChoices' fields
    requirements: {positions_mm: 0.05}                          # as rotvis plan chain took them
    predicted: {positions.P01_mm: 0.031, ...}                   # every one-sigma, its unit's
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path

from core.calibration.document import Calibration
from core.errors import InputError
from core.files import check_schema, dump_yaml, read_yaml, write_atomically
from core.planning.prediction import Noises, Prediction, predict
from core.twin.projected import ProjectedSet, projected_set
from core.twin.rig import Rig
from core.twin.scenarios import SCENARIOS, PlanChoices, SimulationOptions

PLAN_SCHEMA = 1


@dataclass
class PlannedScenario:
    """A scenario's plan of `choices` on a rig: its frames projected and their prediction;
    `notes`: what the prediction left aside (stale sections of the calibration so far)."""

    scenario: str
    seed: int
    choices: PlanChoices
    planned: ProjectedSet
    prediction: Prediction
    notes: list[str]


def predict_scenario(scenario: str, seed: int, rig: Rig, choices: PlanChoices,
                     noises: Noises, so_far: Calibration | None = None,
                     options: SimulationOptions = SimulationOptions()) -> PlannedScenario:
    """Scenario `scenario` (seed `seed`: its intrinsics views' poses) planned with
    `choices` on `rig` (as `options` adjusts it: the main camera's image size, say),
    predicted at `noises`; the current sections of `so_far` (the calibration so far) are
    not calibrated again but enter with their covariance, its stale ones are calibrated
    again (and said so in the notes)."""
    if scenario not in SCENARIOS:
        raise InputError(f"unknown scenario {scenario!r} (known: {', '.join(SCENARIOS)})")
    planned = projected_set(scenario, seed, noise_px=0.0,
                            options=replace(options, choices=choices), rig=rig)
    expected, given, notes = planned.truth, frozenset(), []
    if so_far is not None:
        current = [s for s in so_far.sections() if not s.is_stale
                   and planned.truth.section_at(s.address) is not None]
        notes = [f"{s.label}: stale, calibrated again by the plan" for s in so_far.sections()
                 if s.is_stale]
        expected = planned.truth.with_results(current)
        given = frozenset(s.address for s in current)
    prediction = predict(planned.imageset, planned.frames, expected, noises, given)
    return PlannedScenario(scenario, seed, choices, planned, prediction, notes)


def save_plan(path: str | os.PathLike, plan: PlannedScenario,
              requirements: dict[str, float]) -> None:
    """Write the plan file (see the module), whole or not at all."""
    write_atomically(Path(path), dump_yaml({
        "rotvis_plan": PLAN_SCHEMA, "scenario": plan.scenario, "seed": plan.seed,
        "choices": asdict(plan.choices), "requirements": dict(requirements),
        "predicted": {n: s.value for n, s in plan.prediction.sigmas.items()}}))


@dataclass(frozen=True)
class PlanFile:
    """What a plan file says to shoot: the scenario, its seed and its choices."""

    scenario: str
    seed: int
    choices: PlanChoices


def load_plan(path: str | os.PathLike) -> PlanFile:
    """Read a plan file; InputError naming what is wrong and where."""
    path = Path(path)
    doc = check_schema(read_yaml(path), "rotvis_plan", PLAN_SCHEMA, path, "plan")
    where = str(path)
    scenario, seed, choices = doc.get("scenario"), doc.get("seed", 0), doc.get("choices") or {}
    if scenario not in SCENARIOS:
        raise InputError(f"scenario: {scenario!r} is not one of {', '.join(SCENARIOS)}", where)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed: a whole number from 0, not {seed!r}", where)
    known = {f.name for f in fields(PlanChoices)}
    if not isinstance(choices, dict) or set(choices) - known:
        raise InputError("choices: a mapping of " + ", ".join(sorted(known)), where)
    try:
        return PlanFile(scenario, seed, PlanChoices(**choices))
    except (TypeError, ValueError) as exc:
        raise InputError(f"choices: {exc}", where) from None
