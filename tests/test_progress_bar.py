"""One progress bar per job (issue 34, defect 5): the bar runs once from 0 to 100 %
across a job's stages (images taken, each step's detection and fit, the joint
adjustment) instead of starting again at 0 for every stage, in the application and on
the command line's terminal alike (`core.jobs.Progress.fraction`)."""

from __future__ import annotations

import io

import pytest

from core.jobs import Progress, run_job, share


def test_shares_place_each_part_of_a_job_on_one_scale():
    def part(stage, total):
        for done in range(total + 1):
            yield Progress(stage, done, total)
        return stage

    def job():
        first = yield from share(part("acquiring", 4), 0.0, 0.5)
        inner = yield from share(share(part("detecting", 2), 0.0, 0.6), 0.5, 1.0)
        return first, inner

    seen = []
    assert run_job(job(), seen.append) == ("acquiring", "detecting")
    fractions = [p.fraction for p in seen]
    assert fractions == pytest.approx([0, 0.125, 0.25, 0.375, 0.5, 0.5, 0.65, 0.8])
    assert [p.stage for p in seen] == ["acquiring"] * 5 + ["detecting"] * 3


def test_a_batch_reports_one_fraction_that_never_goes_back(small_intrinsics, tmp_path):
    """Detection, Zhang's fit and the joint adjustment: one scale, ending at 1."""
    from core.formats.imageset import load_imageset
    from core.pipeline.batch import run_batch

    seen = []
    run_job(run_batch(load_imageset(small_intrinsics / "imageset.yaml"), None,
                      ["intrinsics"]), seen.append)
    fractions = [p.fraction for p in seen]
    assert fractions == sorted(fractions) and fractions[-1] == pytest.approx(1.0)
    stages = list(dict.fromkeys(p.stage for p in seen))
    assert stages == ["step 1 of 2 · detecting targets", "step 1 of 2 · calibrating main",
                      "step 2 of 2 · the joint adjustment"]


def test_the_terminal_bar_is_the_whole_jobs():
    from app.cli.progress import TerminalProgress

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    progress = TerminalProgress(stream)
    progress(Progress("detecting", 3, 3, span=(0.0, 0.5)))  # the first half of the job
    progress(Progress("fitting", 0, 1, span=(0.5, 1.0)))
    drawn = stream.getvalue().split("\r")[1:]
    assert drawn[0].startswith("[" + "#" * 15 + "." * 15 + "]  50% detecting: 3/3")
    assert drawn[1].startswith("[" + "#" * 15 + "." * 15 + "]  50% fitting: 0/1")
    progress.close()


@pytest.mark.small_rig
def test_a_wizards_bar_runs_once_from_0_to_100(window, qtbot, twin_intrinsics):
    """The offset's sweep taken on the simulated turntable, its board detected, the axis
    fitted and adjusted jointly: the page's one bar never goes down and ends full, the
    stage named beside it (it restarted at 0 at each: acquiring 100 %, detecting 3 %,
    fitting 0 %, the adjustment 0 %)."""
    twin_intrinsics()
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.start.setValue(-4)
    plan.stop.setValue(4)
    plan.step.setValue(1)
    measure = wizard.page(1)
    values, stages = [], []
    measure.bar.valueChanged.connect(values.append)
    wizard.next()
    measure.worker.signals.progress.connect(
        lambda _: stages.append(measure.status.text()))  # after the page's own slot
    qtbot.waitUntil(lambda: wizard.currentId() == 2, timeout=120000)
    assert values == sorted(values) and values[-1] == measure.bar.maximum() > 0
    assert len(set(values)) > 10  # it moved as the job went, not at its end only
    named = [text.split(": ")[0] for text in stages]
    for stage in ("acquiring", "step 1 of 2 · detecting the offset board",
                  "step 1 of 2 · fitting the axis", "step 2 of 2 · the joint adjustment"):
        assert stage in named
