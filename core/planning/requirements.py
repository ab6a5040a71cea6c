"""An operator's requirements ("the positions to 0.05 mm", "the axes to 0.005 deg") and
whether a prediction meets them, with what limits each one that it does not.

Each kind of requirement covers the figures of one kind (`core.planning.sigmas` names)
and judges them by their worst one-sigma: "the positions to 0.05 mm" asks every
position's (the RMS length of its error in 3-D) to be 0.05 mm or less, so that their
errors are under 0.05 mm on average (0.92 of a position's σ, for Gaussian errors). The
focal lengths are judged relative to their value, in parts per million.

A requirement is met where the σ the calibration will write is within it 19 times in 20
(`Prediction.written_at_most`): the σ written is itself an estimate, and one carried by
few images (a sweep of nine shots) spreads by a third about its expectation, the σ
predicted.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.planning.prediction import Prediction, Share
from core.planning.sigmas import Sigma


@dataclass(frozen=True)
class Kind:
    """A kind of requirement: its option's name, what it speaks of, its unit, and the
    figures it covers (a test of their names)."""

    option: str
    label: str
    unit: str
    covers: tuple[str, ...]  # name prefixes and suffixes: "prefix*suffix"
    relative: bool = False  # one-sigma over the figure's value, in ppm

    def figures(self, sigmas: dict[str, Sigma]) -> list[Sigma]:
        out = []
        for pattern in self.covers:
            prefix, _, suffix = pattern.partition("*")
            out += [s for n, s in sigmas.items() if n.startswith(prefix) and n.endswith(suffix)]
        return out

    def value(self, sigma: Sigma) -> float:
        return sigma.value / abs(sigma.figure) * 1e6 if self.relative else sigma.value


KINDS = {kind.option: kind for kind in (
    Kind("positions_mm", "the localized positions", "mm", ("positions.*_mm",)),
    Kind("axes_deg", "the axes' directions", "deg", ("axes.*.direction_deg",)),
    Kind("axes_mm", "the axes' positions", "mm", ("axes.*.position_mm",)),
    Kind("offset_mm", "the optical centre's distance from the pan axis", "mm",
         ("offset.distance_mm",)),
    Kind("intrinsics_fx_ppm", "the focal lengths", "ppm",
         ("intrinsics.*.fx", "intrinsics.*.fy"), relative=True),
)}


@dataclass(frozen=True)
class Judgement:
    """A requirement judged: its kind and limit, the predicted one-sigma of its worst
    figure (in the kind's unit), the σ the calibration will write for it at most 19 times
    in 20 (what it is judged by), that figure, whether it is met, and the largest share
    of that figure's variance."""

    kind: Kind
    limit: float
    predicted: float
    written_at_most: float
    worst: str
    met: bool
    largest: Share | None

    @property
    def excess(self) -> float:
        """The σ it is judged by over the limit (above 1: not met)."""
        return self.written_at_most / self.limit


def judged(prediction: Prediction, requirements: dict[str, float]) -> list[Judgement]:
    """Each requirement ({option: limit}, KINDS' options) against the prediction; a
    requirement none of whose figures the plan predicts is KeyError naming it."""
    out = []
    for option, limit in requirements.items():
        kind = KINDS[option]
        figures = kind.figures(prediction.sigmas)
        if not figures:
            raise KeyError(option)
        at_most = {s.name: kind.value(s) / s.value * prediction.written_at_most(s.name)
                   for s in figures}
        worst = max(figures, key=lambda s: at_most[s.name])
        budget = prediction.budget(worst.name)
        out.append(Judgement(kind, limit, kind.value(worst), at_most[worst.name], worst.name,
                             at_most[worst.name] <= limit, budget[0] if budget else None))
    return out
