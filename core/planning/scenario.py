"""A plan of the twin's scenarios: its choices predicted on a rig (`predict_scenario`),
the plan file `rotvis plan chain -o` writes and `rotvis simulate --plan` shoots, and
its turntable's shots as a sequence for `rotvis acquire` (`plan_sequence`).

The plan file (YAML):

    rotvis_plan: 1
    scenario: full
    seed: 0
    choices: {intrinsics_views: 8, views_by_camera: {main: 30}, shots_per_position: 8, ...}
    requirements: {positions_mm: 0.05}                          # as rotvis plan chain took them
    predicted: {positions.P01_mm: 0.031, ...}                   # every one-sigma, its unit's
"""

from __future__ import annotations

import os
from collections import Counter
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path

from core.acquisition.hardware import HardwareConfig
from core.acquisition.sequences import PlannedShot, Sequence, axes_procedure
from core.calibration.document import Calibration
from core.errors import InputError
from core.files import check_schema, dump_yaml, read_yaml, write_atomically
from core.planning.noises import Noises
from core.planning.prediction import Prediction, predict
from core.twin.projected import ProjectedSet, projected_set
from core.twin.rig import Rig
from core.twin.rig import sees as twin_sees
from core.twin.scenarios import RIG_TILTS_DEG, SCENARIOS, PlanChoices, SimulationOptions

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

    def frames_by_role(self) -> dict[str, int]:
        """How many frames the plan takes of each role, in the order they come."""
        return dict(Counter(frame.role for frame, _ in self.planned.frames))


def predict_scenario(scenario: str, seed: int, rig: Rig, choices: PlanChoices,
                     noises: Noises, so_far: Calibration | None = None,
                     options: SimulationOptions = SimulationOptions()) -> PlannedScenario:
    """Scenario `scenario` (seed `seed`: its intrinsics views' poses) planned with
    `choices` on `rig` (as `options` adjusts it: the main camera's image size, say),
    predicted at `noises`; the current sections of `so_far` (the calibration so far) are
    not calibrated again but enter with their covariance (a camera's intrinsics views are
    then not taken), its stale ones are calibrated again (and said so in the notes). A
    camera that the plan takes no intrinsics views of (the offset scenario's, whose
    calibration takes them from a file) and the calibration so far does not hold has its
    intrinsics held at the rig's, as known, and the notes say so."""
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
        frames = [(f, d) for f, d in planned.frames
                  if not (f.role == "intrinsics" and f"cameras.{f.camera}" in given)]
        planned = replace(planned, frames=frames, imageset=replace(
            planned.imageset, frames=[f for f, _ in frames]))
    viewed = {f.camera for f, _ in planned.frames if f.role == "intrinsics"}
    unviewed = [c for c in planned.truth.cameras if c not in viewed
                and f"cameras.{c}" not in given]
    notes += [f"camera {c}'s intrinsics: no views in this plan, held at the rig's as known "
              "(--calib gives their uncertainty)" for c in unviewed]
    given |= {f"cameras.{c}" for c in unviewed}
    prediction = predict(planned.imageset, planned.frames, expected, noises, given)
    return PlannedScenario(scenario, seed, choices, planned, prediction, notes)


def choices_document(choices: PlanChoices) -> dict:
    """The choices as a plan file writes them (a camera's own views as a mapping)."""
    return {**asdict(choices), "views_by_camera": dict(choices.views_by_camera)}


def save_plan(path: str | os.PathLike, plan: PlannedScenario,
              requirements: dict[str, float]) -> None:
    """Write the plan file (see the module), whole or not at all."""
    write_atomically(Path(path), dump_yaml({
        "rotvis_plan": PLAN_SCHEMA, "scenario": plan.scenario, "seed": plan.seed,
        "choices": choices_document(plan.choices), "requirements": dict(requirements),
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


AXES_ROLES = ("rig", "register", "axis-pan", "axis-tilt")
BY_THE_OPERATOR = {"intrinsics": "the intrinsics wizard's live capture",
                   "localize": "the localization wizard",
                   "offset-verify": "the offset wizard, after the move"}


def plan_sequence(plan: PlannedScenario, hardware: HardwareConfig, rig: Rig
                  ) -> tuple[Sequence, dict[str, int]]:
    """The plan's turntable shots as a sequence for `rotvis acquire` on `hardware`: seed
    001's procedure at the plan's angles and register places (`axes_procedure`), then the
    offset sweep, as far as the plan has them; a shot is taken by the cameras that see
    its target where `hardware` shows the twin (`rig`'s projection, as the plan has it),
    by every camera of its step on a real rig. Returns it and the frames it leaves to the
    operator ({role: frames}: intrinsics views held by hand, localized positions, the
    sweep after the offset's move: `BY_THE_OPERATOR`)."""
    roles = plan.frames_by_role()
    targets = plan.planned.imageset.targets
    choices, turntable = plan.choices, hardware.turntable.to_spec()
    missing = sorted({f.camera for f, _ in plan.planned.frames if f.role not in
                      BY_THE_OPERATOR} - set(hardware.cameras))
    if missing:
        raise InputError(f"the plan's shots need camera(s) {', '.join(missing)}, which the "
                         "hardware configuration does not have")

    def sees(camera: str, target: str, pan_deg: float, tilt_deg: float,
             place: int | None) -> bool:
        """As the plan's frames were chosen (`core.twin.rig.sees`, as the scenario takes
        them)."""
        if not hardware.takes_simulated([camera]):
            return True
        placed = rig if place is None else rig.with_target_at(
            target, rig.register_place(target, place))
        pose = placed.board_in_camera(camera, placed.board_in_world(target, pan_deg, tilt_deg),
                                      pan_deg, tilt_deg)
        return twin_sees(placed.cameras[camera].model, placed.targets[target].target, pose)

    if any(roles.get(r) for r in AXES_ROLES):
        sequence = axes_procedure(turntable, targets["board"], targets["ref"],
                                  rig_pan_deg=choices.rig_pans_deg(),
                                  rig_tilt_deg=RIG_TILTS_DEG,
                                  pan_sweep_deg=choices.pan_sweep_deg(),
                                  tilt_sweep_deg=choices.tilt_sweep_deg(),
                                  register_shots=choices.register_places,
                                  cameras=hardware.cameras, sees=sees)
    else:
        sequence = Sequence(turntable, {}, {}, [])
    if roles.get("offset"):
        shots = list(sequence.shots)
        for pan in choices.offset_sweep_deg():
            if sees("main", "wall", pan, 0.0, None):
                shots.append(PlannedShot(len(shots), "offset", "wall", ("main",), pan, 0.0))
        sequence = replace(sequence, shots=shots,
                           cameras={**sequence.cameras, "main": dict(hardware.cameras["main"])},
                           targets={**sequence.targets, "wall": targets["wall"]})
    return sequence, {role: n for role, n in roles.items() if role in BY_THE_OPERATOR}
