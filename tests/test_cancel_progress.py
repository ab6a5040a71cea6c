"""Long work that reports progress as it goes and stops soon after a cancel: the fits
stop at their next evaluation (`core.procedures.checkpoints`), detection counts each
image as it is done, the batch's progress says which step of how many it is in, and
a detection pool has no more workers than the processors there are to run them.

The cancels are asked in the middle of a fit, from within one of its evaluations, so
that where they land does not depend on the machine's speed; what is asserted is that
no evaluation starts after the cancel, and the time it took is printed (and bounded
only generously, at `CANCEL_BOUND_S`: a loaded machine must not fail it)."""

from __future__ import annotations

import threading
import time

import pytest

from core.calibration.document import Calibration, load_calibration
from core.errors import Cancelled
from core.formats.imageset import load_imageset
from core.jobs import run_job
from core.pipeline.batch import run_batch, split_step_stage, step_stage
from core.pipeline.context import RunOptions
from core.procedures.checkpoints import fit_job

CANCEL_BOUND_S = 3.0  # the promise is a second; this leaves room for a loaded machine


@pytest.fixture(scope="module")
def axes_set(rendered):
    """The rendered axes scenario and the true intrinsics of its cameras."""
    folder = rendered("axes", 5)
    cameras = load_calibration(folder / "truth.yaml").cameras
    return load_imageset(folder / "imageset.yaml"), Calibration().with_results(
        list(cameras.values()))


@pytest.fixture(scope="module")
def detections(twin_detections):
    """The run's detection cache (`shared_detections`), for this module's batches of the
    set: what they check comes after detection."""
    return str(twin_detections)


def _evaluations_cancelling_at(monkeypatch, owner, name: str, cancel_at: int):
    """Count the calls of method `name` of `owner`, asking for the cancel (the returned
    Event) from within call `cancel_at`: their start times, and the moment it was asked."""
    started: list[float] = []
    asked = threading.Event()
    asked_at: list[float] = []
    method = getattr(owner, name)

    def counted(self, *args, **kwargs):
        started.append(time.monotonic())
        if len(started) == cancel_at:
            asked_at.append(time.monotonic())
            asked.set()
        return method(self, *args, **kwargs)

    monkeypatch.setattr(owner, name, counted)
    return started, asked, asked_at


@pytest.mark.parametrize(("stage", "owner", "name", "cancel_at"), [
    # early in each fit (9 and 15 evaluations on this set; the count moves with the
    # machine's floating point, so the cancel is asked well before the last)
    ("fitting the axes", "core.procedures.axes._AxesModel", "residuals", 3),
    ("the joint adjustment", "core.procedures.adjustment.problem.JointProblem", "evaluate", 3),
])
def test_a_cancel_in_the_middle_of_a_fit_stops_it_before_its_next_evaluation(
        axes_set, detections, monkeypatch, stage, owner, name, cancel_at):
    import importlib

    module, _, cls = owner.rpartition(".")
    started, asked, asked_at = _evaluations_cancelling_at(
        monkeypatch, getattr(importlib.import_module(module), cls), name, cancel_at)
    imageset, calibration = axes_set
    seen = []
    with pytest.raises(Cancelled):
        run_job(run_batch(imageset, calibration, ["rig", "axes"],
                          RunOptions(cache_folder=detections)), seen.append, asked.is_set)
    stopped_at = time.monotonic()
    latency = stopped_at - asked_at[0]
    after = sum(t > asked_at[0] for t in started)
    print(f"{stage}: cancelled {1000 * latency:.0f} ms after it was asked, "
          f"{after} evaluation(s) later")
    assert after == 0  # seen at the next checkpoint: before the fit's next evaluation
    assert latency < CANCEL_BOUND_S
    last = split_step_stage(seen[-1].stage)
    assert last[2] == stage and seen[-1].done == 0  # in the fit, not at its end
    assert not any(t.name == "rotvis-fit" for t in threading.enumerate())


def test_detection_counts_each_image_as_it_is_done_in_its_step(axes_set, tmp_path):
    """Each image of the rig's step counted as it is done (on a pool of two), every stage
    said of its step, of one step here (the sequential chain of the rig step alone)."""
    imageset, calibration = axes_set
    seen = []
    with pytest.raises(Cancelled):  # once detected: the fit is not the point here
        run_job(run_batch(imageset, calibration, ["rig"],
                          RunOptions(workers=2, cache_folder=str(tmp_path), sequential=True)),
                seen.append, lambda: "fitting" in seen[-1].stage)
    detecting = [p for p in seen if p.stage == "step 1 of 1 · detecting the rig's boards"]
    total = len(imageset.frames_of("rig")) + len(imageset.frames_of("register"))
    assert [p.done for p in detecting] == list(range(total + 1))
    assert {p.total for p in detecting} == {total}
    assert all(p.item for p in detecting[1:])  # each names its image


def test_the_steps_are_numbered_in_every_stage(axes_set, detections):
    """Every Progress of a batch says its step: the steps asked for, then the joint
    adjustment, in order."""
    imageset, calibration = axes_set
    seen = []
    run_job(run_batch(imageset, calibration, ["rig", "axes"],
                      RunOptions(cache_folder=detections)), seen.append)
    steps = [split_step_stage(p.stage) for p in seen]
    assert all(s is not None for s in steps)
    assert sorted({(n, count) for n, count, _ in steps}) == [(1, 3), (2, 3), (3, 3)]
    assert [n for n, _, _ in steps] == sorted(n for n, _, _ in steps)
    words = {n: {stage for m, _, stage in steps if m == n} for n in (1, 2, 3)}
    assert words == {1: {"detecting the rig's boards", "fitting the rig"},
                     2: {"detecting the turntable's board", "fitting the axes"},
                     3: {"the joint adjustment"}}


def test_a_step_stage_is_split_back_into_its_words():
    text = step_stage(2, 4, "detecting")
    assert text == "step 2 of 4 · detecting"
    assert split_step_stage(text) == (2, 4, "detecting")
    assert split_step_stage("rendering") is None
    assert split_step_stage("step 2 of 4 detecting") is None


# --- the fits as jobs --------------------------------------------------------------------

def _counting_fit(evaluations: int, checkpoint, done: list | None = None, fail: bool = False):
    """A stand-in for a fit: `evaluations` of them, each after the checkpoint."""
    total = 0
    for k in range(evaluations):
        checkpoint()
        total += k
        if done is not None:
            done.append(k)
    if fail:
        raise ValueError("the fit failed")
    return total


def test_a_fit_as_a_job_reports_each_checkpoint_and_returns_its_result():
    seen = []
    assert run_job(fit_job("fitting the axes", _counting_fit, 5), seen.append) == 10
    assert [(p.stage, p.done, p.total) for p in seen] == [("fitting the axes", 0, 1)] * 5


def test_a_fit_as_a_job_raises_what_the_fit_raises():
    with pytest.raises(ValueError, match="the fit failed"):
        run_job(fit_job("fitting the axes", _counting_fit, 2, fail=True))
    assert not any(t.name == "rotvis-fit" for t in threading.enumerate())


def test_a_fit_as_a_job_stops_at_the_checkpoint_where_it_is_closed():
    done: list[int] = []
    seen = []
    with pytest.raises(Cancelled):
        run_job(fit_job("fitting the axes", _counting_fit, 1000, done=done), seen.append,
                lambda: len(seen) == 3)
    assert done == [0, 1]  # the third checkpoint raised: no third evaluation
    assert not any(t.name == "rotvis-fit" for t in threading.enumerate())


# --- the pool's size ----------------------------------------------------------------------

@pytest.mark.parametrize(("files", "expected"), [
    ({"cpu.max": "150000 100000\n"}, 2),  # cgroup v2: 1.5 processors' worth
    ({"cpu.max": "max 100000\n"}, None),  # no limit
    ({"cpu/cpu.cfs_quota_us": "100000\n", "cpu/cpu.cfs_period_us": "100000\n"}, 1),  # v1
    ({"cpu/cpu.cfs_quota_us": "-1\n", "cpu/cpu.cfs_period_us": "100000\n"}, None),
    ({}, None),  # no control groups mounted
])
def test_the_pool_takes_no_more_processors_than_the_quota_gives(tmp_path, files, expected):
    import os

    from core.workers import usable_cpus

    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    affinity = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else \
        os.cpu_count()
    assert usable_cpus(tmp_path) == (affinity if expected is None else min(affinity,
                                                                           expected))
