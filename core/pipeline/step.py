"""A step of the calibration as the registry declares it, and what one run of it gives.

A `Step` names the frame roles it reads, the kinds of section it needs and those it
writes, the function that runs it (a job, `core.jobs`) and the one that presents what
it wrote (`core.pipeline.summary`). The command line, the batch, the report and the
desktop application are generated from these declarations (`core.pipeline.registry`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from core.calibration.section import Section
from core.detection.images import Detection
from core.formats.imageset import Frame


@dataclass
class StepResult:
    """What one run of a step computed: its sections, its warnings (one sentence each,
    naming the file or frame), the detections it made, and the frames its fit used with
    their points as it used them (corners renumbered where it renumbered them; frames it
    left out are not there), for the joint adjustment that follows the steps."""

    sections: list[Section]
    warnings: list[str] = field(default_factory=list)
    detections: list[Detection] = field(default_factory=list)
    used: list[tuple[Frame, Detection]] = field(default_factory=list)

    def section(self, address: str) -> Section | None:
        return next((s for s in self.sections if s.address == address), None)


@dataclass(frozen=True)
class Step:
    """One procedure of the calibration.

    name: as the command line and the file call it ("axes"); title: what it finds, for
    help texts and the application; roles: the frame roles it reads; needs and writes:
    the kinds of section it reads and writes ("cameras", "rig", "registration",
    "turntable", "offset", "localization"; needs may offer alternatives as "a|b");
    run(context, inputs): the job that computes its `StepResult`; summarize(calibration,
    truth): the `Summary` of each section of its kinds that a calibration holds."""

    name: str
    title: str
    roles: tuple[str, ...]
    needs: tuple[str, ...]
    writes: tuple[str, ...]
    run: Callable
    summarize: Callable

    def writes_address(self, address: str) -> bool:
        return address.split(".")[0] in self.writes
