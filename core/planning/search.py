"""The plan that meets every requirement with few shots: a search over a scenario's
choices (`core.twin.scenarios.PlanChoices`) guided by the budgets.

First the largest plan rotvis offers (`LARGEST`) is predicted: a requirement that even it
does not meet cannot be met with these targets, cameras and noises, and is refused with
what limits it (its worst figure's largest share). Otherwise the search starts from the
smallest plan (`SMALLEST`) and, while a requirement is not met, takes the one furthest
from its limit and raises the choice behind the largest share of its worst figure's
variance that can still be raised (more of one camera's intrinsics views, smaller steps,
more register places, more shots of each position: `KNOBS`); the share is what more
weight on that
part takes off the variance, so each step goes where it helps most. The readings'
share is raised through the shots whose readings the figure hangs on (a position's own
shots, an axis's sweep, the offset sweep). A part that no choice raises (a section given
from elsewhere, the fixed sweep after the move) is passed over. The search is greedy: its
plan meets the requirements with few shots, not provably the fewest; where it finds
none short of the largest plan (every choice behind a requirement raised), the largest
plan is its answer.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from core.planning.prediction import READINGS_PART, ROLE_PARTS, VIEWS_PART, Prediction
from core.planning.requirements import Judgement, judged
from core.twin.scenarios import PlanChoices

SMALLEST = PlanChoices(intrinsics_views=8, rig_pan_step_deg=30.0, register_places=3,
                       pan_sweep_step_deg=20.0, tilt_sweep_step_deg=10.0,
                       offset_sweep_step_deg=2.0, shots_per_position=1)
LEVELS = {  # each choice's values, from the fewest shots to the most
    "intrinsics_views": (8, 12, 15, 20, 30, 45, 60),
    "rig_pan_step_deg": (30.0, 15.0, 10.0, 7.5, 5.0),
    "register_places": (3, 6, 9, 12),
    "pan_sweep_step_deg": (20.0, 10.0, 5.0, 2.5),
    "tilt_sweep_step_deg": (10.0, 5.0, 2.5, 1.25),
    "offset_sweep_step_deg": (2.0, 1.0, 0.5, 0.25),
    "shots_per_position": (1, 2, 4, 8, 16),
}
LARGEST = PlanChoices(**{name: levels[-1] for name, levels in LEVELS.items()})
VIEWS = "intrinsics_views"  # a knob (VIEWS, camera): that camera's views
KNOBS = {ROLE_PARTS[role]: knob for role, knob in (  # a part of the chain: its choice
    ("rig", "rig_pan_step_deg"), ("register", "register_places"),
    ("axis-pan", "pan_sweep_step_deg"), ("axis-tilt", "tilt_sweep_step_deg"),
    ("offset", "offset_sweep_step_deg"))}
MOST_STEPS = sum(len(levels) for levels in LEVELS.values())


@dataclass
class Searched:
    """The search's end: the plan's choices and their prediction, each requirement judged
    there, and the steps it took ((choice raised, the part whose share raised it); a
    camera's views as "intrinsics_views CAMERA")."""

    choices: PlanChoices
    prediction: Prediction
    judgements: list[Judgement]
    steps: list[tuple[str, str]]


class Unreachable(Exception):
    """A requirement that the largest plan does not meet: its judgement there."""

    def __init__(self, judgement: Judgement):
        super().__init__(judgement)
        self.judgement = judgement


def knob_for(part: str, figure: str) -> str | None:
    """The choice that gives `part` of the chain more weight for `figure` (None: none
    does): a field of `PlanChoices`, or "intrinsics_views CAMERA" for a camera's views."""
    if part.endswith(VIEWS_PART):
        return f"{VIEWS} {part.removesuffix(VIEWS_PART)}"
    if part.endswith("'s frames"):
        return "shots_per_position"
    if part == READINGS_PART:
        if figure.startswith("positions."):
            return "shots_per_position"
        if figure.startswith("offset."):
            return "offset_sweep_step_deg"
        if ".tilt." in figure:
            return "tilt_sweep_step_deg"
        if ".pan." in figure or figure.startswith("axes."):
            return "pan_sweep_step_deg"
        return None
    return KNOBS.get(part)


def raised(choices: PlanChoices, knob: str) -> PlanChoices | None:
    """`choices` with `knob` (`knob_for`'s) at its next level; None at its last."""
    name, _, camera = knob.partition(" ")
    levels = LEVELS[name]
    value = choices.views_of(camera) if camera else getattr(choices, name)
    rising = levels[-1] > levels[0]  # more views, places, shots; smaller steps
    later = [v for v in levels if v != value and (v > value) == rising]
    if not later:
        return None
    return choices.with_views(camera, later[0]) if camera else \
        replace(choices, **{name: later[0]})


def search(predict_for: Callable[[PlanChoices], Prediction], requirements: dict[str, float],
           start: PlanChoices = SMALLEST) -> Searched:
    """The plan from `start` that meets `requirements` ({option: limit}, as `judged`
    takes them); `predict_for(choices)` predicts a plan. Unreachable for a requirement
    that the largest plan does not meet."""
    most = predict_for(LARGEST)
    largest = judged(most, requirements)
    unmet = [j for j in largest if not j.met]
    if unmet:
        raise Unreachable(max(unmet, key=lambda j: j.excess))
    choices, steps = start, []
    for _ in range(MOST_STEPS + 1):
        prediction = predict_for(choices)
        judgements = judged(prediction, requirements)
        unmet = [j for j in judgements if not j.met]
        if not unmet:
            return Searched(choices, prediction, judgements, steps)
        worst = max(unmet, key=lambda j: j.excess)
        for share in prediction.budget(worst.worst):
            knob = knob_for(share.part, worst.worst)
            more = raised(choices, knob) if knob else None
            if more is not None:
                choices = more
                steps.append((knob, share.part))
                break
        else:
            break  # every choice behind it at its largest, others not
    return Searched(LARGEST, most, largest, steps)  # met there, and nowhere smaller found
