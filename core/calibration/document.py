"""The calibration: every section of calibration.yaml as typed objects, read, merged, kept
valid and written (FORMATS.md section 3).

A `Calibration` holds each camera's intrinsics, the rig, the main camera's registration,
the turntable's axes, the offset and the localized positions, each with its provenance
and validity, and the top-level keys of other writers as they were. It is immutable:
`with_results` returns a new one in which the sections given replace those at their
places, and every section computed from a replaced one (directly or through others)
is made stale; `after_camera_moved` makes stale what depends on a camera's place.

Files of schema 1 (before provenance) are migrated when read: each section gets a
provenance whose identity is a digest of its content (the same every time the file is
read), marked with what the old file said (its time, its software, whether it was
simulated), and whose inputs are the sections the step that writes it reads.
"""

from __future__ import annotations

import copy
import hashlib
import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path

import yaml

from core.calibration.cameras import CameraIntrinsics
from core.calibration.fields import Fields
from core.calibration.localization import LocalizationSection
from core.calibration.offset import OffsetSection
from core.calibration.provenance import SOFTWARE, now_utc
from core.calibration.rig import (
    DEFAULT_REFERENCE,
    Registration,
    RigSection,
    read_camera_pose,
)
from core.calibration.section import Section
from core.calibration.turntable import TurntableSection
from core.errors import SchemaError
from core.files import check_schema, dump_yaml, read_yaml, write_atomically
from core.messages import say

SCHEMA_VERSION = 2
HEADER = ("rotvis_calibration", "created", "software")
KIND = say("calibration file")


@dataclass(frozen=True, eq=False)
class Calibration:
    """The whole rig's calibration. `extra`: top-level keys this version does not read;
    `file_created`, `file_software`: when and by what the file it was read from was
    written (a new write stamps its own)."""

    cameras: dict[str, CameraIntrinsics] = field(default_factory=dict)
    rig: RigSection | None = None
    registration: Registration | None = None
    turntable: TurntableSection | None = None
    offset: OffsetSection | None = None
    localization: LocalizationSection | None = None
    extra: dict = field(default_factory=dict)
    file_created: str | None = None
    file_software: str | None = None

    def sections(self) -> Iterator[Section]:
        """Every section, in the order of the file."""
        yield from self.cameras.values()
        for section in (self.rig, self.registration, self.turntable, self.offset,
                        self.localization):
            if section is not None:
                yield section

    def section_at(self, address: str) -> Section | None:
        """The section at `address` ("cameras.main", "rig", "registration", "turntable",
        "offset", "localization"), or None."""
        if address.startswith("cameras."):
            return self.cameras.get(address.removeprefix("cameras."))
        if address not in _SINGLE:
            raise ValueError(f"no section address {address!r}")
        return getattr(self, address)

    def by_id(self, identity: str) -> Section | None:
        return next((s for s in self.sections() if s.provenance.id == identity), None)

    @property
    def is_empty(self) -> bool:
        return next(self.sections(), None) is None

    @property
    def simulated(self) -> bool:
        """Whether any section came, directly or through its inputs, from the twin."""
        return any(s.provenance.simulated for s in self.sections())

    def _put(self, section: Section) -> Calibration:
        if isinstance(section, CameraIntrinsics):
            return replace(self, cameras={**self.cameras, section.name: section})
        return replace(self, **{section.address: section})

    def with_results(self, results: Iterable[Section], since: str | None = None
                     ) -> Calibration:
        """This calibration with `results` in their places; every section computed from a
        section they replace is made stale (the reason names what changed, `since` when:
        now by default). A result that is already here (the same identity) keeps its state:
        a file that holds it too does not know that it became stale here."""
        since = since or now_utc()
        out, changed = self, {}
        for section in results:
            old = out.section_at(section.address)
            if old is not None and old.provenance.id != section.provenance.id:
                changed[old.provenance.id] = f"{old.label} (computed again on {since})"
            elif old is not None and old.is_stale:  # the same result, from a file that
                section = replace(section, validity=old.validity)  # does not know it is stale
            out = out._put(section)
        return out._stale_dependents(changed, since)

    def merged_with(self, other: Calibration, since: str | None = None) -> Calibration:
        """`other`'s sections (and top-level keys) over this calibration's."""
        merged = self.with_results(other.sections(), since)
        return replace(merged, extra={**self.extra, **other.extra})

    def camera_names(self) -> list[str]:
        """The cameras this calibration speaks of (their intrinsics, the rig's, the frames
        its sections are in), in the order of the file."""
        names = [*self.cameras, *(self.rig.cameras if self.rig else ())]
        names += [frame for s in self.sections() if (frame := getattr(s, "frame", None))]
        return list(dict.fromkeys(names))

    def after_camera_moved(self, camera: str, because: str, since: str | None = None
                           ) -> Calibration:
        """Every section that depends on where `camera` stands (in its frame, or placing
        it: the main camera's registration, the axes in its frame, its offset, the
        positions located with it) made stale `because`, and what was computed from them."""
        since = since or now_utc()
        out, changed = self, {}
        for section in self.sections():
            if getattr(section, "frame", None) == camera and not section.is_stale:
                out = out._put(section.made_stale(because, since))
                changed[section.provenance.id] = say("{section} (stale: {because})",
                                                     section=section.label, because=because)
        return out._stale_dependents(changed, since)

    def newly_stale(self, after: Calibration) -> list[str]:
        """The labels of the sections that are usable here and stale in `after` (this
        calibration as `with_results` or `after_camera_moved` would make it), in the order
        of the file: what a change would mark stale. A section `after` replaces (another
        identity at its place) is not among them."""
        return [section.label for section in after.sections() if section.is_stale
                and (old := self.by_id(section.provenance.id)) is not None
                and not old.is_stale]

    def _stale_dependents(self, changed: dict[str, str], since: str) -> Calibration:
        """Every section whose inputs include a changed identity made stale, until none is
        left (what was computed from a stale section is stale too). `changed`: identity ->
        what became of that section, as a phrase."""
        out, pending = self, dict(changed)
        while pending:
            identity, what = pending.popitem()
            for section in list(out.sections()):
                if identity in section.provenance.inputs and not section.is_stale:
                    because = say("it was computed from {what}", what=what)
                    out = out._put(section.made_stale(because, since))
                    pending[section.provenance.id] = say("{section} (stale: {because})",
                                                         section=section.label,
                                                         because=because)
        return out


_SINGLE = ("rig", "registration", "turntable", "offset", "localization")


# --- reading and writing -----------------------------------------------------------------

def load_calibration(path: str | os.PathLike) -> Calibration:
    """Read a calibration file: SchemaError when it is not one, is of a newer schema, or
    a value in it is not what it should be (saying which and where)."""
    path = Path(path)
    document = check_schema(read_yaml(path, KIND), "rotvis_calibration", SCHEMA_VERSION, path,
                            KIND)
    return calibration_from_document(document, str(path), path.parent)


def save_calibration(path: str | os.PathLike, calibration: Calibration) -> None:
    """Write `calibration` whole or not at all, stamped with the time and this rotvis."""
    path = Path(path)
    write_atomically(path, dump_yaml(calibration_document(calibration, path.parent)))


def calibration_document(calibration: Calibration, folder: Path | None) -> dict:
    """The calibration as the plain document of a file in `folder`."""
    out: dict = {"rotvis_calibration": SCHEMA_VERSION, "created": now_utc(),
                 "software": SOFTWARE}
    cameras = {name: c.to_document(folder) for name, c in calibration.cameras.items()}
    if calibration.rig is not None:
        for name, pose in calibration.rig.pose_documents().items():
            cameras.setdefault(name, {})["pose_in_reference"] = pose
    if cameras:
        out["cameras"] = cameras
    placing = calibration.rig or calibration.registration
    if placing is not None:
        out["rig_reference"] = placing.reference
    for key, section in (("rig", calibration.rig),
                         ("main_in_reference", calibration.registration),
                         ("turntable", calibration.turntable), ("offset", calibration.offset),
                         ("localization", calibration.localization)):
        if section is not None:
            out[key] = section.to_document(folder)
    out.update(calibration.extra)
    return out


def calibration_from_document(document: dict, where: str, folder: Path | None
                              ) -> Calibration:
    """The calibration in a document of any schema this version reads (older ones are
    migrated first); `where` names it in errors, `folder` is where its paths start."""
    document = copy.deepcopy(document)
    version = document.get("rotvis_calibration", SCHEMA_VERSION)
    if version < 2:
        document = _migrated_from_1(document, where)
    root = Fields(document, where)
    root.mark_read(*HEADER)
    reference = root.text("rig_reference", DEFAULT_REFERENCE)
    cameras, poses = {}, {}
    entries = root.sub("cameras")
    for name in (entries.mapping if entries is not None else {}):
        entry = entries.required_sub(str(name))
        if "pose_in_reference" in entry:
            poses[str(name)] = read_camera_pose(entry.required_sub("pose_in_reference"))
        if "camera_matrix" in entry or "provenance" in entry:
            cameras[str(name)] = CameraIntrinsics.from_fields(str(name), entry, folder)
        elif set(entry.mapping) - {"pose_in_reference"}:
            raise SchemaError(say("a camera entry holds intrinsics (camera_matrix, dist_coeffs, "
                                  "image_size) or a pose_in_reference"), entry.where)
    rig = root.sub("rig")
    if poses and rig is None:
        raise SchemaError(say("cameras have a pose_in_reference but there is no 'rig' "
                              "section"), where)
    registration, turntable = root.sub("main_in_reference"), root.sub("turntable")
    offset, localization = root.sub("offset"), root.sub("localization")
    return Calibration(
        cameras=cameras,
        rig=None if rig is None else RigSection.from_fields(reference, rig, poses, folder),
        registration=None if registration is None else Registration.from_fields(
            reference, registration, folder),
        turntable=None if turntable is None else TurntableSection.from_fields(turntable,
                                                                              folder),
        offset=None if offset is None else OffsetSection.from_fields(offset, folder),
        localization=None if localization is None else LocalizationSection.from_fields(
            localization, folder),
        extra=root.rest(inside=False), file_created=_header_text(document, "created"),
        file_software=_header_text(document, "software"))


def _header_text(document: dict, key: str) -> str | None:
    value = document.get(key)
    return None if value is None else str(value)


# --- schema 1 -------------------------------------------------------------------------------

MIGRATED_BY = "an earlier rotvis (schema 1: no provenance was kept)"


def _migrated_from_1(document: dict, where: str) -> dict:
    """A schema-1 document as schema 2: every section given a provenance (a stable
    identity from its content; its inputs, the sections the step that writes it reads)
    and the state valid; the top-level `simulated` mark moved into every section."""
    simulated = "simulated" in document
    document.pop("simulated", None)
    created, software = str(document.get("created", "")), str(document.get("software", ""))
    cameras = document.get("cameras") or {}
    if not isinstance(cameras, dict):
        raise SchemaError(say("'cameras' must map camera names to their results"), where)
    placed = [n for n, e in cameras.items() if isinstance(e, dict) and "pose_in_reference" in e]
    if placed and "rig" not in document:
        document["rig"] = {}
    reference = document.get("rig_reference", DEFAULT_REFERENCE)
    identities: dict[str, str] = {}

    def stamp(mapping: object, address: str, inputs: list[str]) -> dict:
        """A copy of `mapping` with its provenance (a copy: YAML aliases may share one)."""
        if not isinstance(mapping, dict):
            raise SchemaError(say("must be a mapping of keys to values"), f"{where}: {address}")
        content = yaml.safe_dump({k: v for k, v in mapping.items() if k != "pose_in_reference"},
                                 sort_keys=True)
        identity = hashlib.sha256(f"{address}\n{content}".encode()).hexdigest()[:12]
        identities[address] = identity
        return {**mapping, "state": "valid", "provenance": {
            "id": identity, "inputs": [identities[a] for a in inputs if a in identities],
            "simulated": simulated, "by": MIGRATED_BY, "software": software,
            "created": created}}

    document["cameras"] = cameras = dict(cameras)
    for name, entry in cameras.items():
        if isinstance(entry, dict) and "camera_matrix" in entry:
            cameras[name] = stamp(entry, f"cameras.{name}", [])
    auxiliary = [f"cameras.{n}" for n in cameras if n != "main"]
    turntable = document.get("turntable")
    in_main = isinstance(turntable, dict) and turntable.get("frame", "main") == "main"
    for key, address, inputs in (
            ("rig", "rig", [f"cameras.{n}" for n in [reference, *placed]]),
            ("main_in_reference", "registration",
             ["cameras.main", f"cameras.{reference}", "rig"]),
            ("turntable", "turntable", auxiliary + ["rig"] + (["registration"] if in_main
                                                              else [])),
            ("offset", "offset", ["cameras.main"]),
            ("localization", "localization",
             ["cameras.main", "turntable" if turntable is not None else "offset"])):
        if document.get(key) is not None:
            document[key] = stamp(document[key], address, inputs)
    document["rotvis_calibration"] = 2
    return document
