"""The steps of a calibration run in order on one image set (batch mode, and every front
end): each reads the calibration so far, adds its sections, and the next one reads
them.

Their progress says which step of how many it is in: the stage of each `Progress` is
`step_stage(number, count, stage)`, "step 2 of 4 · detecting the rig's boards" (the joint
adjustment counts as the last step), which `split_step_stage` takes apart again for a
front end that translates the stage's own words.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TypeVar

from core.calibration.document import Calibration
from core.calibration.provenance import ImageSetRef
from core.errors import InputError
from core.formats.given import check_for_imageset, read_given_calibration
from core.formats.imageset import ImageSet
from core.jobs import Job, share
from core.messages import say
from core.pipeline.context import RunOptions, StepContext, StepInputs
from core.pipeline.registry import STEP_NAMES, STEPS, has_frames, step_named
from core.pipeline.step import StepResult

T = TypeVar("T")
STEP_STAGE = re.compile(r"step (\d+) of (\d+) · (.*)", re.DOTALL)


def step_stage(number: int, count: int, stage: str) -> str:
    """A stage as the batch reports it: "step 2 of 4 · detecting"."""
    return f"step {number} of {count} · {stage}"


def split_step_stage(text: str) -> tuple[int, int, str] | None:
    """(number, count, stage) of a stage that `step_stage` wrote; None for another."""
    matched = STEP_STAGE.fullmatch(text)
    return None if matched is None else (int(matched[1]), int(matched[2]), matched[3])


def _as_step(job: Job[T], number: int, count: int) -> Job[T]:
    """`job`, its Progress said of step `number` of `count` and placed in that step's
    equal share of the batch's bar (`core.jobs.share`); closed, it closes `job`."""
    placed = share(job, (number - 1) / count, number / count)
    try:
        while True:
            try:
                progress = next(placed)
            except StopIteration as stop:
                return stop.value
            yield replace(progress, stage=step_stage(number, count, progress.stage))
    finally:
        placed.close()


@dataclass
class BatchReport:
    """The calibration after the steps, each step's result, and notes on the set."""

    calibration: Calibration
    steps: dict[str, StepResult]
    notes: list[str] = field(default_factory=list)

    @property
    def warnings(self) -> list[str]:
        return self.notes + [w for result in self.steps.values() for w in result.warnings]

    @property
    def sections(self) -> list:
        """Every section the steps computed, in their order."""
        return [s for result in self.steps.values() for s in result.sections]


def supplied_calibration(imageset: ImageSet, calib_path: str | os.PathLike | None
                         ) -> Calibration:
    """Earlier results given with the set: its `calibration` file, the cameras'
    `intrinsics` files, then `calib_path` (the command line's --calib), later ones
    winning. Each is rotvis's calibration file or another tool's
    (`core.formats.given.read_given_calibration`); one of another tool's is checked
    against the set (`check_for_imageset`). A camera's `intrinsics` file that holds one
    camera of another name (or none) gives that camera's; a --calib file naming no
    camera gives the intrinsics of the set's only camera."""
    supplied = Calibration()
    if imageset.calibration:
        supplied = supplied.merged_with(_given(imageset, imageset.path_of(
            imageset.calibration)))
    for name, entry in imageset.cameras.items():
        if not entry.intrinsics:
            continue
        path = imageset.path_of(entry.intrinsics)
        cameras = read_given_calibration(path, name).cameras
        if name in cameras:
            chosen = cameras[name]
        elif len(cameras) == 1:
            chosen = replace(next(iter(cameras.values())), name=name)
        else:
            raise InputError(f"holds no camera named {name!r} (it has: "
                             f"{', '.join(cameras) or 'none'})", str(path))
        check_for_imageset(Calibration(cameras={name: chosen}), imageset, path)
        supplied = supplied.with_results([chosen])
    if calib_path:
        supplied = supplied.merged_with(_given(imageset, calib_path))
    return supplied


def _given(imageset: ImageSet, path: str | os.PathLike) -> Calibration:
    """The calibration file at `path`, checked against the set; a camera it does not
    name is the set's only camera."""
    unnamed = next(iter(imageset.cameras)) if len(imageset.cameras) == 1 else None
    given = read_given_calibration(path, unnamed)
    check_for_imageset(given, imageset, path)
    return given


def run_batch(imageset: ImageSet, calibration: Calibration | None = None,
              steps: list[str] | None = None, options: RunOptions = RunOptions()
              ) -> Job[BatchReport]:
    """Run every requested step that the set has frames for (all such when `steps` is
    None), each over the calibration so far, then (unless `options.sequential`) the
    joint adjustment of every frame they used, whose sections replace theirs; returns
    the calibration with the results.
    A step that reads a stale section stops with `core.errors.StaleInput` unless
    `options.allow_stale`."""
    wanted = steps or [s.name for s in STEPS if has_frames(imageset, s)]
    for name in wanted:
        step_named(name)
    if not wanted:
        raise InputError(say("the image set has no frames for any step this version runs "
                             "({steps})", steps=", ".join(STEP_NAMES)))
    for name in wanted:
        step = step_named(name)
        if not has_frames(imageset, step):
            raise InputError(say("the image set has no frames for the {step} step (roles "
                                 "{roles})", step=name, roles=", ".join(step.roles)))
    current = calibration or Calibration()
    context = StepContext(imageset, ImageSetRef(Path(imageset.manifest).resolve(),
                                                imageset.sha256()), options)
    results: dict[str, StepResult] = {}
    chosen = [step for step in STEPS if step.name in wanted]
    count = len(chosen) + (0 if options.sequential else 1)
    for number, step in enumerate(chosen, start=1):
        inputs = StepInputs(current, step.name, options.allow_stale)
        result = yield from _as_step(step.run(context, inputs), number, count)
        results[step.name] = result
        current = current.with_results(result.sections)
    notes = []
    if imageset.outside:
        shown = ", ".join(imageset.outside[:3]) + (", ..." if len(imageset.outside) > 3 else "")
        notes.append(say("{count} file(s) outside the set's folder were read, as allowed "
                         "(--allow-outside): {files}", count=len(imageset.outside),
                         files=shown))
    if not options.sequential:
        from core.pipeline.joint import adjust_jointly

        joint = yield from _as_step(adjust_jointly(context, results, current), count, count)
        adjusted = {s.address: s for s in joint.sections}
        for result in results.values():
            result.sections = [adjusted.get(s.address, s) for s in result.sections]
        current = current.with_results(joint.sections)
        notes += joint.warnings
    handled = {role for step in STEPS for role in step.roles}
    left = sorted({f.role for f in imageset.frames if f.role not in handled})
    if left:
        notes.append(say("frames of role(s) {roles} are not processed by this version",
                         roles=", ".join(left)))
    return BatchReport(current, results, notes)
