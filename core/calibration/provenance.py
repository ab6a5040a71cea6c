"""Where every result of a calibration came from, and whether it still holds
(FORMATS.md section 3.1).

Every section carries a `Provenance`: its identity, the image set it was computed from
(path and a content hash), the identities of the sections it was computed from, whether
any of that was simulated, and which command or wizard of which rotvis made it, when.
Its `Validity` says whether it still holds: a section whose inputs changed after it was
computed (new intrinsics of a camera it used, a new rig, the main camera moved) is
stale, with the reason and since when.
"""

from __future__ import annotations

import os
import uuid
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from pathlib import Path

from core import __version__
from core.calibration.fields import Fields
from core.errors import SchemaError

SOFTWARE = f"rotvis {__version__}"


def now_utc() -> str:
    """The time now, as the calibration file writes times (ISO 8601, UTC, seconds)."""
    return datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def new_id() -> str:
    """A fresh identity for a result."""
    return uuid.uuid4().hex[:12]


@dataclass(frozen=True)
class ImageSetRef:
    """An image set a result came from: its manifest (absolute) and the SHA-256 of the
    manifest and of every image it names (`core.formats.imageset.ImageSet.sha256`)."""

    manifest: Path
    sha256: str


@dataclass(frozen=True)
class Provenance:
    """Where a section came from. `inputs`: the identities of the sections it was
    computed from; `stale_inputs_used`: the stale ones among them that the user asked to
    use anyway (--allow-stale), each as a sentence."""

    id: str
    by: str
    created: str
    simulated: bool
    software: str = SOFTWARE
    image_set: ImageSetRef | None = None
    inputs: tuple[str, ...] = ()
    stale_inputs_used: tuple[str, ...] = ()

    @classmethod
    def new(cls, by: str, *, simulated: bool, image_set: ImageSetRef | None = None,
            inputs: tuple[str, ...] = (), stale_inputs_used: tuple[str, ...] = ()
            ) -> Provenance:
        """The provenance of a result made now by this rotvis."""
        return cls(new_id(), by, now_utc(), simulated, SOFTWARE, image_set, tuple(inputs),
                   tuple(stale_inputs_used))

    def to_document(self, folder: Path | None) -> dict:
        """As written in a calibration file in `folder` (image-set paths relative to it
        when the set lies inside it)."""
        out: dict = {"id": self.id}
        if self.image_set is not None:
            out["image_set"] = _written_path(self.image_set.manifest, folder)
            out["image_set_sha256"] = self.image_set.sha256
        out.update(inputs=list(self.inputs), simulated=self.simulated, by=self.by,
                   software=self.software, created=self.created)
        if self.stale_inputs_used:
            out["stale_inputs_used"] = list(self.stale_inputs_used)
        return out

    @classmethod
    def from_fields(cls, fields: Fields, folder: Path | None) -> Provenance:
        image_set = None
        if "image_set" in fields:
            path = Path(fields.text("image_set"))
            if not path.is_absolute() and folder is not None:
                path = folder / path
            image_set = ImageSetRef(Path(os.path.normpath(path)),
                                    fields.text("image_set_sha256", ""))
        return cls(id=fields.text("id"), by=fields.text("by", "unknown"),
                   created=fields.text("created", ""), simulated=fields.flag("simulated"),
                   software=fields.text("software", ""), image_set=image_set,
                   inputs=fields.texts("inputs", ()),
                   stale_inputs_used=fields.texts("stale_inputs_used", ()))


def _written_path(path: Path, folder: Path | None) -> str:
    if folder is not None:
        try:
            return Path(path).resolve().relative_to(Path(folder).resolve()).as_posix()
        except ValueError:
            pass
    return str(path)


@dataclass(frozen=True)
class Validity:
    """Whether a section still holds: `stale_because` (a sentence) and `stale_since`
    (when it became stale) are set when it does not."""

    stale_because: str | None = None
    stale_since: str | None = None

    @property
    def is_stale(self) -> bool:
        return self.stale_because is not None

    @property
    def state(self) -> str:
        return "stale" if self.is_stale else "valid"

    def to_document(self) -> dict:
        out: dict = {"state": self.state}
        if self.is_stale:
            out.update(stale_because=self.stale_because, stale_since=self.stale_since)
        return out

    @classmethod
    def from_fields(cls, fields: Fields) -> Validity:
        state = fields.text("state", "valid")
        if state not in ("valid", "stale"):
            raise SchemaError(f"'state' must be valid or stale, not {state!r}", fields.where)
        if state == "valid":
            fields.mark_read("stale_because", "stale_since")
            return VALID
        return cls(fields.text("stale_because", "its inputs changed"),
                   fields.text("stale_since", ""))


VALID = Validity()


def became_stale(validity: Validity, because: str, since: str) -> Validity:
    """`validity` made stale (a section already stale keeps its first reason)."""
    return validity if validity.is_stale else replace(validity, stale_because=because,
                                                      stale_since=since)
