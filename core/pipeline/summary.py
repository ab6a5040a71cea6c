"""One presentation of every section: the figures with their one-sigma and units, the
diagnostics, the tables and the charts' data, that the command line prints, the report
renders and the desktop application shows, all formatted here, so that a figure reads
the same wherever it appears.

A value with an uncertainty is rounded where its one-sigma's second significant digit
is ("81.991 ± 0.087 mm"); one without, to the decimals its figure asks for.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from core.calibration.section import Section
from core.messages import say


def std_decimals(std: float | None) -> int | None:
    """The decimals that give a one-sigma uncertainty two significant digits."""
    if std is None or not math.isfinite(std) or std <= 0:
        return None
    return max(0, 1 - math.floor(math.log10(std)))


def number(value: float, decimals: int | None = None, sign: bool = False) -> str:
    """A number with `decimals` places (six significant digits when None); NaN as
    "undetermined"."""
    if isinstance(value, int | float) and not isinstance(value, bool) and not math.isfinite(
            value):
        return "undetermined" if math.isnan(value) else ("∞" if value > 0 else "−∞")
    plus = "+" if sign else ""
    if isinstance(value, int) and decimals is None:
        return f"{value:{plus}d}"
    return f"{value:{plus}.{decimals}f}" if decimals is not None else f"{value:{plus}.6g}"


def vector(values: Sequence[float], decimals: int) -> str:
    return "[" + ", ".join(number(float(v), decimals) for v in values) + "]"


def with_unit(text: str, unit: str) -> str:
    return f"{text}{unit}" if unit in ("°", "") else f"{text} {unit}"


def measured(value, std: float | None, unit: str = "", decimals: int | None = None) -> str:
    """'value ± σ unit', the value rounded where its σ's second significant digit is; a
    vector value as [a, b, c] with the σ of the whole after it."""
    places = std_decimals(std)
    if places is None:
        places = decimals
    if isinstance(value, Sequence) and not isinstance(value, str):
        text = vector(value, places if places is not None else 3)
    elif isinstance(value, str):
        text = value
    else:
        text = number(value, places)
    if std is not None:
        spread = number(std, std_decimals(std)) if std_decimals(std) is not None else number(std)
        text += f" ± {spread}"
    return with_unit(text, unit)


METHOD_LABELS = {"adjustment": say("joint adjustment"), "joint": say("joint fit"),
                 "coordinate_transformation": say("coordinate transformation")}


def method_label(method: str | None) -> str:
    """How a result's method reads: the joint adjustment of every frame, a step's own
    joint fit, or as the section names it."""
    return METHOD_LABELS.get(method, method or say("as given"))


@dataclass(frozen=True)
class Figure:
    """One result: `key` names it for good ("offset.distance"); `truth`: how it compares
    with the digital twin's truth, as a phrase, when that is known."""

    key: str
    label: str
    value: object
    unit: str = ""
    std: float | None = None
    decimals: int | None = None
    truth: str | None = None

    @property
    def text(self) -> str:
        """The value ± σ with its unit, as every front end shows it."""
        return measured(self.value, self.std, self.unit, self.decimals)


@dataclass(frozen=True)
class Table:
    """Rows of formatted cells under `columns`; `detail`: long tables the report and the
    application show, and the command line leaves out."""

    key: str
    caption: str
    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    detail: bool = False


@dataclass(frozen=True)
class Point:
    """One point of a chart: x (None: the points are numbered, as bars), y, its one-sigma,
    what it is, and whether it is flagged (rejected, left out)."""

    x: float | None
    y: float
    std: float | None = None
    label: str = ""
    flagged: bool = False


@dataclass(frozen=True)
class Series:
    """The data of a chart: `kind` "bars" (one a view or frame) or "curve" (y against x
    with its error bars); `flagged`: what a flagged point is."""

    key: str
    caption: str
    kind: str
    x_label: str
    y_label: str
    points: tuple[Point, ...]
    flagged: str = ""


@dataclass(frozen=True)
class Summary:
    """One section as every front end shows it: its title, `section` (for its provenance
    and validity), its figures, notes (diagnostics, one sentence each), tables and
    charts."""

    key: str
    title: str
    section: Section
    figures: tuple[Figure, ...] = ()
    notes: tuple[str, ...] = ()
    tables: tuple[Table, ...] = ()
    series: tuple[Series, ...] = field(default=())

    def figure(self, key: str) -> Figure:
        return next(f for f in self.figures if f.key == key)

    @property
    def state_note(self) -> str | None:
        """What the section's provenance and validity ask the reader to know: stale (why,
        since when), simulated."""
        parts = []
        validity = self.section.validity
        if validity.is_stale:
            parts.append(say("stale since {since}: {because}", since=validity.stale_since,
                             because=validity.stale_because))
        if self.section.provenance.simulated:
            parts.append(say("from simulated images (the digital twin)"))
        if len(parts) == 2:
            return say("{stale}; {simulated}", stale=parts[0], simulated=parts[1])
        return parts[0] if parts else None
