"""A calibration file's one writer, and a project folder: its calibration.yaml and the
image sets taken into it.

Every result reaches a calibration file through `CalibrationFile.commit`: under a lock
(so that two writers at once never lose each other's sections) the file is read again,
the results are put in their places (what was computed from the sections they replace
becomes stale) and the file is written whole. A file that is not a rotvis calibration
(another program's, broken YAML) is never touched: its results are read from and
written to the rotvis calibration beside it (`CalibrationFile.in_use`), made by the first
commit, which says so once; the later ones write into it too.

A project keeps every acquisition in a new folder under `sets/` (`new_set`): raw image
sets are never deleted or written over; only a set that no result names and that was
stopped part way is taken up again (`resumable_set`).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

from core.calibration.document import Calibration, load_calibration, save_calibration
from core.calibration.provenance import now_utc
from core.calibration.section import Section
from core.errors import InputError
from core.files import check_writable
from core.messages import say

CALIBRATION_FILE = "calibration.yaml"
SETS_FOLDER = "sets"


@dataclass(frozen=True)
class InUse:
    """The file a calibration file's results are read from and written to: `path`, the
    file itself, or while that is not a rotvis calibration the one beside it;
    `calibration`, what it holds (empty before it is written); `refused`: then why the
    file itself is not one (None when it is used)."""

    path: Path
    calibration: Calibration
    refused: InputError | None = None


@dataclass(frozen=True)
class Written:
    """Where a commit wrote, the calibration now in that file, and what the user must be
    told (None: nothing; else one sentence, e.g. that the results went beside a foreign
    file)."""

    path: Path
    calibration: Calibration
    note: str | None = None


class CalibrationFile:
    """One calibration file (a project's calibration.yaml, the command line's -o)."""

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)

    def read(self) -> Calibration:
        """The calibration in the file (empty when there is none); SchemaError when the
        file is not a rotvis calibration, in one sentence."""
        if not self.path.exists():
            return Calibration()
        return load_calibration(self.path)

    def in_use(self) -> InUse:
        """Where the results are, and the calibration there: this file when it is absent
        or a rotvis calibration; else (another program's, broken, unreadable), the file
        left as it is, the first of STEM-1.SUFFIX, STEM-2.SUFFIX, ... beside it that is a
        rotvis calibration (an earlier commit wrote it) or, before any, the first free
        name."""
        try:
            return InUse(self.path, self.read())
        except InputError as exc:  # not one, or not readable
            refused = exc
        for number in range(1, 10000):
            beside = CalibrationFile(self.path.with_name(
                f"{self.path.stem}-{number}{self.path.suffix}"))
            try:
                return InUse(beside.path, beside.read(), refused)
            except InputError:  # another program's too, or unreadable: not ours to write
                continue
        raise InputError(say("no free name beside it for the results"), str(self.path))

    def commit(self, sections: Iterable[Section]) -> Written:
        """Put `sections` into the file in use (`in_use`), in order, and write it; a
        foreign or broken file is left as it is, and the commit that makes the file
        beside it says so."""
        sections = list(sections)
        with self._locked():
            in_use = self.in_use()
            created = not in_use.path.exists()
            calibration = in_use.calibration.with_results(sections)
            save_calibration(in_use.path, calibration)
        if in_use.refused is None or not created:
            return Written(in_use.path, calibration)
        return Written(in_use.path, calibration, say(
            "{name} is not a rotvis calibration file ({reason}): it was left as it is, and "
            "these results were written to {beside}", name=self.path.name,
            reason=in_use.refused.message, beside=str(in_use.path)))

    def record_camera_moved(self, camera: str, because: str) -> Written:
        """Mark stale what depends on where `camera` stands (`because` says what moved
        it) in the file in use (`in_use`), and write it; InputError, the file untouched,
        when there is no file, it holds no calibration to mark, or nothing in it of that
        camera, or it is not a rotvis calibration and none is beside it (why it is not)."""
        if not self.path.is_file():
            raise InputError(say("file not found"), str(self.path))
        with self._locked():
            in_use = self.in_use()
            current = in_use.calibration
            if not in_use.path.is_file():  # nothing of rotvis's beside a foreign file
                raise in_use.refused or InputError(say("file not found"), str(in_use.path))
            if current.is_empty:
                raise InputError(say("holds no results to mark"), str(in_use.path))
            if camera not in current.camera_names():
                raise InputError(say("holds no camera {camera} (its cameras: {cameras})",
                                     camera=camera,
                                     cameras=", ".join(current.camera_names())),
                                 str(in_use.path))
            calibration = current.after_camera_moved(camera, because)
            save_calibration(in_use.path, calibration)
        return Written(in_use.path, calibration)

    def staled_by_commit(self, sections: Iterable[Section]) -> list[str]:
        """The labels of the sections that `commit(sections)` would mark stale (as
        `Calibration.with_results` does), the files untouched; none when there is no
        file in use yet."""
        current = self.in_use().calibration
        return current.newly_stale(current.with_results(list(sections)))

    def staled_by_camera_moved(self, camera: str, because: str) -> list[str]:
        """The labels of the sections that `record_camera_moved(camera, because)` would
        mark stale (as `Calibration.after_camera_moved` does), the files untouched; none
        when it would refuse (no file in use, no such camera)."""
        current = self.in_use().calibration
        if current.is_empty or camera not in current.camera_names():
            return []
        return current.newly_stale(current.after_camera_moved(camera, because))

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        """Hold the file's lock (a hidden file beside it) while reading and writing it."""
        folder = self.path.parent if str(self.path.parent) else Path(".")
        check_writable(folder)  # one line naming it, not an OS error about the lock
        lock = folder / f".{self.path.name}.lock"
        with open(lock, "a+b") as handle:
            _lock(handle)
            try:
                yield
            finally:
                _unlock(handle)


def _lock(handle) -> None:
    try:
        import fcntl
    except ImportError:  # Windows
        import msvcrt

        handle.seek(0)
        while True:
            try:
                msvcrt.locking(handle.fileno(), msvcrt.LK_LOCK, 1)
                return
            except OSError:  # LK_LOCK gives up after ten seconds: try again
                continue
    fcntl.flock(handle.fileno(), fcntl.LOCK_EX)


def _unlock(handle) -> None:
    try:
        import fcntl
    except ImportError:
        import msvcrt

        handle.seek(0)
        msvcrt.locking(handle.fileno(), msvcrt.LK_UNLCK, 1)
        return
    fcntl.flock(handle.fileno(), fcntl.LOCK_UN)


class Project:
    """A project folder: calibration.yaml and the image sets under sets/."""

    def __init__(self, folder: str | os.PathLike):
        self.folder = Path(folder)
        self.calibration_file = CalibrationFile(self.folder / CALIBRATION_FILE)

    def calibration(self) -> Calibration:
        """The project's calibration so far, from the file in use (calibration.yaml, or
        beside it while that is not a rotvis calibration: `CalibrationFile.in_use`)."""
        return self.calibration_file.in_use().calibration

    def commit(self, sections: Iterable[Section]) -> Written:
        return self.calibration_file.commit(sections)

    def new_set(self, kind: str) -> Path:
        """A new, empty folder for an acquisition of `kind` ("offset", "axes", ...):
        sets/KIND-001, -002, ..., never one that exists."""
        sets = self.folder / SETS_FOLDER
        sets.mkdir(parents=True, exist_ok=True)
        taken = [_number(p.name, kind) for p in sets.glob(f"{kind}-*")]
        number = max([n for n in taken if n is not None], default=0) + 1
        while True:
            folder = sets / f"{kind}-{number:03d}"
            try:
                folder.mkdir()
                return folder
            except FileExistsError:
                number += 1

    def resumable_set(self, kind: str, is_unfinished: Callable[[Path], bool]) -> Path:
        """The latest set of `kind` if it was stopped part way (`is_unfinished(folder)`)
        and no result names it, to be completed; else a new set."""
        sets = sorted((p for p in (self.folder / SETS_FOLDER).glob(f"{kind}-*")
                       if _number(p.name, kind) is not None),
                      key=lambda p: _number(p.name, kind))
        if sets and is_unfinished(sets[-1]) and not self.is_used(sets[-1]):
            return sets[-1]
        return self.new_set(kind)

    def is_used(self, folder: Path) -> bool:
        """Whether a result in the project's calibration came from the image set in
        `folder` (a calibration that does not read counts as naming every set)."""
        try:
            calibration = self.calibration()
        except InputError:
            return True
        manifests = {s.provenance.image_set.manifest.parent.resolve()
                     for s in calibration.sections() if s.provenance.image_set is not None}
        return Path(folder).resolve() in manifests


def _number(name: str, kind: str) -> int | None:
    tail = name.removeprefix(f"{kind}-")
    return int(tail) if tail.isdigit() and tail != name else None


def moved_by_the_alignment(camera: str, stopped: bool = False) -> str:
    """Why the sections that depend on where `camera` stands are stale after the closed-loop
    alignment moved it (`stopped`: the operator stopped it part way), now."""
    if stopped:
        return say("the {camera} camera was moved by the alignment of {time}, stopped part "
                   "way", camera=camera, time=now_utc())
    return say("the {camera} camera was moved by the alignment of {time}", camera=camera,
               time=now_utc())


def moved_by_hand(camera: str) -> str:
    """Why they are stale after the operator moved `camera` by hand before a check, now."""
    return say("the {camera} camera was moved by hand before the check of {time}",
               camera=camera, time=now_utc())


def moved_as_said(camera: str) -> str:
    """Why they are stale after the operator said `camera` was moved on its stage, now."""
    return say("the {camera} camera was moved on its stage, as the operator said on {time}",
               camera=camera, time=now_utc())


def place_not_restored(camera: str, reason: str) -> str:
    """Why they are stale when the simulated rig's stage under `camera` could not be put
    back where it was left (`reason`: what was wrong with the file that keeps it), now."""
    return say("the {camera} camera's place on the simulated rig's stage could not be "
               "restored on {time} ({reason})", camera=camera, time=now_utc(), reason=reason)
