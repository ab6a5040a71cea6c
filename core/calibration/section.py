"""What every section of a calibration has: its provenance, its validity, and the keys
of other writers it holds (kept as they were, so that nothing written by a newer rotvis
or another tool is lost on save)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Self

from core.calibration.fields import Fields
from core.calibration.provenance import VALID, Provenance, Validity, became_stale


@dataclass(frozen=True, kw_only=True, eq=False)
class Section:
    """The part every section shares; `extra`: keys this version does not read."""

    provenance: Provenance
    validity: Validity = VALID
    extra: dict = field(default_factory=dict)

    @property
    def is_stale(self) -> bool:
        return self.validity.is_stale

    def made_stale(self, because: str, since: str) -> Self:
        return replace(self, validity=became_stale(self.validity, because, since))

    def envelope(self, folder: Path | None) -> dict:
        """The provenance and state keys of this section as written in `folder`."""
        return {"provenance": self.provenance.to_document(folder),
                **self.validity.to_document()}


def read_envelope(fields: Fields, folder: Path | None) -> dict:
    """The keyword arguments of `Section` read from a section's mapping (its own keys are
    read by the section; `fields.rest()` is left for its `extra`)."""
    return {"provenance": Provenance.from_fields(fields.required_sub("provenance"), folder),
            "validity": Validity.from_fields(fields)}

