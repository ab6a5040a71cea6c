"""Planning to an accuracy (`core.planning`): a plan's predicted one-sigmas, their budgets,
the requirements judged, the noises a calibration measured, and `rotvis plan chain`.
(The predictions against the one-sigmas the adjustment writes over seeds:
tests/test_joint_honesty.py.)"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from core.planning.noises import Noises
from core.planning.prediction import predict
from core.twin.projected import projected_set

ROOT = Path(__file__).resolve().parents[1]
NOISE_PX, READING_DEG = 0.02, 0.003


@pytest.fixture(scope="module")
def full_plan():
    """The twin's `full` plan (seed 0) projected without noise, and its prediction."""
    planned = projected_set("full", 0, noise_px=0.0)
    return planned, predict(planned.imageset, planned.frames, planned.truth,
                            Noises(NOISE_PX, READING_DEG))


def test_a_plan_predicts_every_figure_a_calibration_writes(full_plan):
    _, prediction = full_plan
    names = set(prediction.sigmas)
    for expected in ("intrinsics.main.fx", "intrinsics.aux4.cy", "rig.aux3.translation_mm",
                     "registration.main.rotation_deg", "axes.pan.direction_deg",
                     "axes.tilt.position_mm", "axes_in_reference.pan.position_mm",
                     "axes.skew_deg", "axes.miss_mm", "offset.distance_mm",
                     "offset.after_move_mm", "positions.P01_mm", "positions.P12_mm"):
        assert expected in names
    assert all(s.value > 0 and np.isfinite(s.value) for s in prediction.sigmas.values())
    # the prediction is the calibration's file as it would be written, σ and all
    section = prediction.calibration.turntable
    assert section.axes.pan.direction_std_deg == prediction.sigmas[
        "axes.pan.direction_deg"].value


@pytest.mark.parametrize("name", ["positions.P03_mm", "axes.tilt.direction_deg",
                                  "intrinsics.main.fx", "rig.aux2.rotation_deg",
                                  "offset.distance_mm"])
def test_a_budgets_shares_sum_to_the_figures_variance(full_plan, name):
    _, prediction = full_plan
    shares = prediction.budget(name)
    total = sum(s.variance for s in shares)
    assert total == pytest.approx(prediction.sigmas[name].value ** 2, rel=1e-9)
    assert sum(s.fraction for s in shares) == pytest.approx(1.0)
    assert all(s.variance >= 0 for s in shares)
    assert [s.variance for s in shares] == sorted((s.variance for s in shares), reverse=True)


def test_a_part_given_more_weight_takes_its_share_off_the_variance(full_plan):
    """A part's share is the variance's derivative along its information: its frames
    weighed 2 % more (their noise over sqrt(1.02)) take 2 % of its share off the
    variance, to first order, here within 10 % of that."""
    planned, prediction = full_plan
    name = "positions.P03_mm"
    shares = {s.part: s.variance for s in prediction.budget(name)}
    groups = {o.noise_group for o in prediction.figures.assembled.problem.observations}
    weighed = {g: NOISE_PX / np.sqrt(1.02) for g in groups if g.endswith(" register")}
    again = predict(planned.imageset, planned.frames, planned.truth,
                    Noises(NOISE_PX, READING_DEG, weighed))
    change = prediction.sigmas[name].value ** 2 - again.sigmas[name].value ** 2
    assert change == pytest.approx(0.02 * shares["register shots"], rel=0.1)
    readings = predict(planned.imageset, planned.frames, planned.truth,
                       Noises(NOISE_PX, READING_DEG / np.sqrt(1.02)))
    change = prediction.sigmas[name].value ** 2 - readings.sigmas[name].value ** 2
    assert change == pytest.approx(0.02 * shares["turntable readings"], rel=0.1)


def test_requirements_are_judged_with_what_limits_those_not_met(full_plan):
    """By the σ the calibration will write at most 19 times in 20, of the kind's worst
    figure."""
    from core.planning.requirements import judged

    _, prediction = full_plan
    loose, tight = judged(prediction, {"axes_deg": 1.0, "positions_mm": 0.01})
    directions = [n for n in prediction.sigmas if n.startswith("axes.")
                  and n.endswith(".direction_deg")]
    assert loose.met and loose.worst in directions
    assert loose.written_at_most == max(prediction.written_at_most(n) for n in directions)
    assert loose.predicted == prediction.sigmas[loose.worst].value
    positions = [n for n in prediction.sigmas if n.startswith("positions.")]
    assert not tight.met and tight.written_at_most == max(
        prediction.written_at_most(n) for n in positions)
    assert tight.largest == prediction.budget(tight.worst)[0]
    with pytest.raises(KeyError):
        judged(replace(prediction, sigmas={}), {"offset_mm": 0.1})


def test_the_sigma_written_at_most_spreads_with_the_figures_degrees_of_freedom(full_plan):
    """The σ a calibration writes spreads as sqrt(χ²_ν / ν) about the predicted, ν the
    figure's degrees of freedom: fewer for one carried by a few images (the tilt axis's
    direction: a sweep of 17 shots) than for a position, carried by its own frames' many
    points."""
    from scipy.stats import chi2

    _, prediction = full_plan
    for name in ("axes.tilt.direction_deg", "positions.P03_mm", "intrinsics.main.fx"):
        dof = prediction.degrees_of_freedom(name)
        assert dof >= 3
        assert prediction.written_at_most(name) == pytest.approx(
            prediction.sigmas[name].value * np.sqrt(chi2.ppf(0.95, dof) / dof))
    assert prediction.degrees_of_freedom("axes.tilt.direction_deg") < \
        prediction.degrees_of_freedom("positions.P03_mm")


def test_the_noises_a_calibration_measured_are_those_its_adjustment_estimated(tmp_path):
    from core.calibration.document import load_calibration, save_calibration
    from core.planning.prediction import written
    from core.procedures.adjustment.assembly import assemble
    from core.procedures.adjustment.covariance import covariance
    from core.procedures.adjustment.figures import JointFigures
    from core.procedures.adjustment.solver import adjust

    made = projected_set("rig-and-axes", 1, noise_px=NOISE_PX)
    computed = {s.address for s in made.truth.sections()}
    assembled = assemble(made.imageset, made.frames, made.truth, computed)
    solution = adjust(assembled.problem, assembled.start)
    figures = JointFigures(assembled, solution.state, covariance(assembled.problem, solution))
    save_calibration(tmp_path / "calibration.yaml", written(made.truth, computed, figures,
                                                             solution, made.frames))
    noises = Noises.measured(load_calibration(tmp_path / "calibration.yaml"), 0.3, 0.01)
    assert noises.by_group == pytest.approx(solution.noise_px)
    assert noises.reading_deg == pytest.approx(solution.reading_noise_deg)
    assert min(noises.by_group.values()) > 0.015 and max(noises.by_group.values()) < 0.025
    # a group it did not measure: its camera's median, else the default
    assert noises.of("intrinsics aux2 circles localize") == pytest.approx(float(np.median(
        [v for g, v in solution.noise_px.items() if g.startswith("intrinsics aux2 ")])))
    assert noises.of("intrinsics side chessboard rig") == 0.3


def test_rotvis_plan_chain_plans_to_the_requirements_and_prints_a_budget(tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "app", "plan", "chain", "--scenario", "rig-and-axes",
         "--noise-px", str(NOISE_PX), "--axes-deg", "0.01", "--axes-mm", "1",
         "--budget", "axes.pan.direction_deg", "-o", str(tmp_path / "plan.yaml"), "--json"],
        cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout)
    assert result["sigmas"]["axes.pan.direction_deg"]["unit"] == "deg"
    directions, positions = result["requirements"]
    assert (directions["option"], directions["met"]) == ("axes_deg", True)
    assert directions["predicted"] <= directions["written_at_most"] <= 0.01
    assert positions["met"]
    assert result["sigmas"][directions["worst"]]["value"] == directions["predicted"]
    budget = result["budgets"]["axes.pan.direction_deg"]
    assert sum(s["variance"] for s in budget) == pytest.approx(
        result["sigmas"]["axes.pan.direction_deg"]["value"] ** 2)
    from core.planning.scenario import choices_document, load_plan

    assert choices_document(load_plan(tmp_path / "plan.yaml").choices) == result["choices"]
    refused = subprocess.run([sys.executable, "-m", "app", "plan", "chain", "--scenario",
                              "rig-and-axes", "--positions-mm", "0.1"],
                             cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert refused.returncode == 2
    assert refused.stderr.strip().splitlines()[-1].endswith(
        "--positions-mm: the rig-and-axes plan measures none of these figures")


def _rig_and_axes_predictor(calls: list):
    from core.planning.scenario import predict_scenario
    from core.twin.rig import default_rig

    rig = default_rig()

    def predict_for(choices):
        calls.append(choices)
        return predict_scenario("rig-and-axes", 0, rig, choices,
                                Noises(NOISE_PX, READING_DEG)).prediction

    return predict_for


def test_the_search_meets_the_requirements_by_raising_what_their_budgets_say():
    from core.planning.search import LARGEST, SMALLEST, knob_for, search

    calls = []
    predict_for = _rig_and_axes_predictor(calls)
    smallest = predict_for(SMALLEST)
    worst = max(s.value for n, s in smallest.sigmas.items() if n.endswith("direction_deg")
                and n.startswith("axes."))
    searched = search(predict_for, {"axes_deg": 0.6 * worst})
    assert calls[1] == LARGEST and calls[2] == SMALLEST  # is it possible at all, then up
    [judgement] = searched.judgements
    assert judgement.met and judgement.predicted <= 0.6 * worst
    assert searched.steps and all(knob_for(part, "axes.pan.direction_deg") == knob
                                  for knob, part in searched.steps)
    assert searched.choices != LARGEST
    for knob, _ in searched.steps:  # each knob raised from the smallest plan's
        name, _, camera = knob.partition(" ")
        assert (searched.choices.views_of(camera) != SMALLEST.views_of(camera)) if camera \
            else getattr(searched.choices, name) != getattr(SMALLEST, name)


def test_a_requirement_the_largest_plan_cannot_meet_is_refused_naming_what_limits_it():
    """0.001 mm for positions of a 7 x 7 grid of 15 mm spacing at up to 1.45 m."""
    run = subprocess.run([sys.executable, "-m", "app", "plan", "chain", "--positions-mm",
                          "0.001"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 2
    [line] = [t for t in run.stderr.splitlines() if "cannot reach" in t]
    assert "--positions-mm 0.001: the localized positions cannot reach 0.001 mm" in line
    assert "the largest plan gives" in line and "the largest share of positions." in line


def test_a_plan_file_holds_the_choices_and_is_refused_where_it_is_wrong(tmp_path):
    from core.errors import InputError
    from core.planning.scenario import load_plan, predict_scenario, save_plan
    from core.twin.rig import default_rig
    from core.twin.scenarios import PlanChoices

    choices = PlanChoices(intrinsics_views=9, views_by_camera={"main": 12},
                          shots_per_position=3, register_places=4)
    plan = predict_scenario("rig-and-axes", 2, default_rig(), choices,
                            Noises(NOISE_PX, READING_DEG))
    roles = [(f.role, f.camera) for f, _ in plan.planned.frames]
    assert sum(r == "register" for r, _ in roles) == 2 * 4
    assert roles.count(("intrinsics", "main")) == 12 and roles.count(("intrinsics", "aux3")) == 9
    save_plan(tmp_path / "plan.yaml", plan, {"axes_deg": 0.01})
    loaded = load_plan(tmp_path / "plan.yaml")
    assert (loaded.scenario, loaded.seed, loaded.choices) == ("rig-and-axes", 2, choices)
    for text, wrong in (("choices: {views: 3}", "choices: a mapping of"),
                        ("choices: {views_by_camera: {main: 0}}", "views_by_camera.main must"),
                        ("choices: {register_places: 13}", "register places"),
                        ("scenario: nowhere", "scenario: 'nowhere' is not one of")):
        bad = tmp_path / "bad.yaml"
        bad.write_text("rotvis_plan: 1\nscenario: full\nseed: 0\n" + text + "\n")
        with pytest.raises(InputError, match=wrong):
            load_plan(bad)
    run = subprocess.run([sys.executable, "-m", "app", "simulate", "full", "--plan",
                          str(tmp_path / "plan.yaml"), "-o", str(tmp_path / "set")],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and "is a plan of the rig-and-axes scenario, not of full" in \
        run.stderr and not (tmp_path / "set").exists()


def test_a_plan_for_a_requirement_meets_it_once_rendered_and_calibrated(rendered,
                                                                        small_intrinsics):
    """The main camera's focal lengths to 40 ppm at 640 x 512 px, planned as a lab would:
    with the corner noise that a first calibration of the camera measured (the twin's 15
    views of seed 2). The plan's views (seed 4), rendered by the twin and calibrated by
    `rotvis batch`'s pipeline, give fx and fy their σ within the requirement, and errors
    within 3 σ."""
    from core.formats.imageset import load_imageset
    from core.jobs import run_job
    from core.pipeline.batch import run_batch
    from core.planning.scenario import predict_scenario
    from core.planning.search import search
    from core.twin.rig import default_rig
    from core.twin.scenarios import SimulationOptions
    from core.twin.truth import load_truth

    def calibrated(folder):
        return run_job(run_batch(load_imageset(folder / "imageset.yaml"))).calibration

    first = calibrated(small_intrinsics)
    noises = Noises.measured(first, 0.3, READING_DEG)
    assert noises.by_group.keys() == {"intrinsics main chessboard intrinsics"}
    options, rig = SimulationOptions(image_size=(640, 512)), default_rig()

    def predict_for(choices):
        return predict_scenario("intrinsics", 4, rig, choices, noises,
                                options=options).prediction

    searched = search(predict_for, {"intrinsics_fx_ppm": 40.0})
    assert searched.steps and searched.judgements[0].met
    folder = rendered("intrinsics", 4, image_size=(640, 512), choices=searched.choices)
    camera, truth = calibrated(folder).cameras["main"], load_truth(folder).calibration
    k, real = camera.model.camera_matrix, truth.cameras["main"].model.camera_matrix
    for std, place in zip(camera.focal_std_px, ((0, 0), (1, 1)), strict=True):
        assert std / k[place] * 1e6 <= 40.0
        assert abs(k[place] - real[place]) < 3 * std


def test_a_plans_turntable_shots_make_a_sequence_for_rotvis_acquire(tmp_path):
    from collections import Counter

    from core.acquisition.hardware import ControllerEntry, HardwareConfig, simulated_hardware
    from core.acquisition.sequences import load_sequence, save_sequence
    from core.errors import InputError
    from core.planning.scenario import plan_sequence, predict_scenario
    from core.twin.rig import default_rig
    from core.twin.scenarios import PlanChoices

    rig = default_rig()
    choices = PlanChoices(rig_pan_step_deg=30.0, register_places=5, pan_sweep_step_deg=20.0,
                          offset_sweep_step_deg=2.0, shots_per_position=3)
    plan = predict_scenario("full", 1, rig, choices, Noises(NOISE_PX, READING_DEG))
    sequence, left = plan_sequence(plan, simulated_hardware(), rig)
    planned = Counter((f.role, f.camera) for f, _ in plan.planned.frames if f.role not in left)
    taken = Counter((s.role, c) for s in sequence.shots for c in s.cameras)
    # the same frames, but where a board stands at the edge of a view: the plan judged the
    # shot at its true angles, the sequence at its readings (0.003 deg apart, on the twin)
    assert set(taken) == set(planned)
    assert sum(abs(taken[k] - planned[k]) for k in planned) <= 2
    assert left == {"intrinsics": 75, "localize": 36, "offset-verify": 13}
    assert [s.place for s in sequence.shots if s.role == "register"] == [1, 2, 3, 4, 5]
    assert sorted({s.pan_deg for s in sequence.shots if s.role == "offset"}) == \
        choices.offset_sweep_deg()
    save_sequence(tmp_path / "sequence.yaml", sequence)
    assert load_sequence(tmp_path / "sequence.yaml") == sequence
    # on a real rig every camera of a step takes its shots; one it lacks is named
    real = HardwareConfig(ControllerEntry("pi-gcs", "/dev/ttyUSB0", {"pan": "1", "tilt": "2"}),
                          {name: {"backend": "opencv", "source": 0} for name in
                           ("main", "aux1", "aux2", "aux3", "aux4")})
    every, _ = plan_sequence(plan, real, rig)
    assert all(s.cameras == ("aux1", "aux2", "aux3", "aux4") for s in every.shots
               if s.role in ("rig", "axis-pan", "axis-tilt"))
    with pytest.raises(InputError, match=r"camera\(s\) aux2, aux3, aux4, main, which the "):
        plan_sequence(plan, replace(real, cameras={"aux1": {"backend": "opencv", "source": 0}}),
                      rig)


def test_the_axes_wizard_plans_its_shots_to_the_requirement(window, qtbot):
    """On the simulated rig (its whole scenario, intrinsics views too): the axes'
    directions to 0.003°, planned off the UI thread, set the procedure's shots and say
    what the plan predicts; 0.0001° is refused in one sentence naming what limits it."""
    import re

    wizard = window.open_axes()
    source = wizard.page(0)
    assert source.simulated.isChecked() and source.planning.isEnabled()
    source.requirement.setValue(0.003)
    source.plan_button.click()
    assert not source.isComplete()  # no Next while the plan may still change the shots
    qtbot.waitUntil(lambda: source.plan_button.isEnabled(), timeout=180000)
    assert source.isComplete()
    text = source.plan_note.text()
    assert text.startswith("Planned: rig shots every") and source.choices is not None, text
    predicted = float(re.search(r"the axes' directions to ([0-9.]+)°", text).group(1))
    at_most = float(re.search(r"will write at most ([0-9.]+)°, 19 times in 20", text).group(1))
    assert predicted <= at_most <= 0.003
    choices = source.choices
    assert source.register_shots.value() == choices.register_places
    assert wizard.procedure == {"rig_pan_deg": choices.rig_pans_deg(),
                                "pan_sweep_deg": choices.pan_sweep_deg(),
                                "tilt_sweep_deg": choices.tilt_sweep_deg()}
    assert f"{choices.intrinsics_views} intrinsics views a camera" in text
    assert all(f", {camera} {views}" in text for camera, views in choices.views_by_camera)
    source.requirement.setValue(0.0001)
    source.plan_button.click()
    qtbot.waitUntil(lambda: source.plan_button.isEnabled(), timeout=180000)
    assert source.plan_note.text().startswith("No plan reaches 0.0001° with these boards, "
                                              "cameras and noises: the most shots give ")
    assert re.search(r"limited most by (turntable readings|pan sweep|tilt sweep|rig shots|"
                     r"register shots|\w+'s intrinsics views) \(\d+ % of its variance\)\.$",
                     source.plan_note.text()), source.plan_note.text()
    source.requirement.setValue(0.003)
    source.plan_button.click()
    qtbot.waitUntil(lambda: source.plan_button.isEnabled(), timeout=180000)
    source.turntable.setChecked(True)  # a plan for the other source is dropped
    assert source.choices is None and wizard.procedure == {}
    assert source.plan_note.text().startswith("The plan was made for the other source")
    source.saved.setChecked(True)
    assert not source.planning.isEnabled()
    source.path.setText(str(source.project))  # a folder that exists: Next is offered
    assert source.isComplete()


def test_a_camera_the_plan_takes_no_views_of_is_held_and_said_so():
    """The offset scenario's sweep with the main camera's intrinsics from elsewhere (as
    its calibration takes them): held at the rig's, not estimated from the sweep alone
    (which predicted the distance at 1.3 mm where held it is 0.09 mm), and said so."""
    from core.planning.scenario import predict_scenario
    from core.twin.rig import default_rig
    from core.twin.scenarios import PlanChoices

    plan = predict_scenario("offset", 0, default_rig(), PlanChoices(),
                            Noises(NOISE_PX, READING_DEG))
    assert plan.notes == ["camera main's intrinsics: no views in this plan, held at the rig's "
                          "as known (--calib gives their uncertainty)"]
    assert "intrinsics.main.fx" not in plan.prediction.sigmas
    assert plan.prediction.sigmas["offset.distance_mm"].value < 0.1


def test_the_calibration_so_far_enters_with_its_covariance_and_its_stale_sections_are_redone():
    """A rig-and-axes plan over a calibration of aux2's intrinsics (current, with their
    covariance) and of main's (stale): aux2 takes no views and its intrinsics are a prior
    (the axes as sure as with its views taken again, within 10 %), main's views are taken
    again, and the stale section is said so."""
    from core.calibration.document import Calibration
    from core.planning.scenario import predict_scenario
    from core.twin.rig import default_rig
    from core.twin.scenarios import PlanChoices

    rig, noises = default_rig(), Noises(NOISE_PX, READING_DEG)
    fresh = predict_scenario("rig-and-axes", 3, rig, PlanChoices(), noises)
    cameras = fresh.prediction.calibration.cameras
    so_far = Calibration().with_results([
        cameras["aux2"], cameras["main"].made_stale("moved", "2026-12-25T00:00:00Z")])
    plan = predict_scenario("rig-and-axes", 3, rig, PlanChoices(), noises, so_far)
    viewed = {f.camera for f, _ in plan.planned.frames if f.role == "intrinsics"}
    assert viewed == {"main", "aux1", "aux3", "aux4"}
    assert plan.notes == [f"{cameras['main'].label}: stale, calibrated again by the plan"]
    assert [p.keys for p in plan.prediction.figures.assembled.problem.priors] == [
        ("intrinsics aux2",)]
    again = plan.prediction.sigmas["axes.pan.direction_deg"].value
    assert again == pytest.approx(fresh.prediction.sigmas["axes.pan.direction_deg"].value,
                                  rel=0.1)
    assert plan.prediction.sigmas["intrinsics.aux2.fx"].value == cameras["aux2"].focal_std_px[0]


def test_rotvis_plan_chain_refuses_a_folder_it_cannot_write_before_any_work(tmp_path):
    for option in ("-o", "--sequence"):
        run = subprocess.run([sys.executable, "-m", "app", "plan", "chain", "--scenario",
                              "rig-and-axes", option, str(tmp_path / "none" / "out.yaml"), "-q"],
                             cwd=ROOT, capture_output=True, text=True, timeout=60)
        assert run.returncode == 2, run.stderr
        assert run.stderr.strip() == (f"rotvis: error: {tmp_path / 'none'}: the folder to "
                                      "write into does not exist")


def test_the_search_answers_the_largest_plan_where_raising_what_limits_runs_out():
    """A requirement the largest plan meets, where the budget of every smaller plan names
    only a part no choice raises (the sweep after the offset's move): the largest plan
    is the answer. Plans here are stand-ins that say their σ (the search's logic alone)."""
    from core.planning.prediction import Share
    from core.planning.search import LARGEST, search
    from core.planning.sigmas import Sigma

    class Stand:
        def __init__(self, value):
            self.sigmas = {"offset.distance_mm": Sigma("offset.distance_mm", value, "mm")}

        def written_at_most(self, name):
            return self.sigmas[name].value

        def budget(self, name):
            return [Share("sweep after the move", self.sigmas[name].value ** 2, 1.0)]

    searched = search(lambda c: Stand(0.01 if c == LARGEST else 0.1), {"offset_mm": 0.05})
    assert searched.choices == LARGEST and searched.judgements[0].met and not searched.steps


def test_a_position_seen_is_planned_to_the_fewest_shots_that_reach_the_accuracy(full_plan):
    """The localize wizard's plan of the position it sees (`core.planning.position`): its
    shots as many as the chain's, the σ the whole chain predicts for that position
    (within 5 %: through the calibration so far, the axes' and intrinsics' covariance
    carry what the chain's other frames give it); the fewest shots whose σ is written
    within the limit 19 times in 20, one fewer not; the σ falls with the shots until the
    calibration so far limits it; refused in one line without the turntable's axes."""
    from core.calibration.document import Calibration
    from core.errors import InputError
    from core.planning.position import MOST_SHOTS, PLANNED, plan_position, predict_position

    planned, prediction = full_plan
    frame, seen = next((f, d) for f, d in planned.frames if f.position == "P03")
    target = planned.imageset.targets[frame.target]
    noises = Noises(NOISE_PX, READING_DEG)
    name = f"positions.{PLANNED}_mm"

    def at_most(shots: int, calibration=prediction.calibration) -> float:
        return predict_position(calibration, target, seen.points_px, seen.image_size,
                                frame.pan_deg, frame.tilt_deg, shots, noises
                                ).written_at_most(name)

    shots = sum(f.position == "P03" for f, _ in planned.frames)
    alone = predict_position(prediction.calibration, target, seen.points_px, seen.image_size,
                             frame.pan_deg, frame.tilt_deg, shots, noises).sigmas[name].value
    assert alone == pytest.approx(prediction.sigmas["positions.P03_mm"].value, rel=0.05)
    one, floor = at_most(1), at_most(MOST_SHOTS)
    assert floor < one / 1.5
    limit = floor + 0.3 * (one - floor)
    plan = plan_position(prediction.calibration, target, seen.points_px, seen.image_size,
                         frame.pan_deg, frame.tilt_deg, limit, noises)
    assert plan.met and 1 < plan.shots < MOST_SHOTS
    assert at_most(plan.shots) == pytest.approx(plan.written_at_most_mm)
    assert plan.written_at_most_mm <= limit < at_most(plan.shots - 1)
    hopeless = plan_position(prediction.calibration, target, seen.points_px, seen.image_size,
                             frame.pan_deg, frame.tilt_deg, floor / 2, noises)
    assert not hopeless.met and hopeless.shots == MOST_SHOTS
    assert hopeless.largest.part.startswith("given") and hopeless.largest.fraction > 0.5
    cameras_only = Calibration().with_results(list(prediction.calibration.cameras.values()))
    with pytest.raises(InputError, match="turntable axes"):
        at_most(1, cameras_only)


def test_a_live_capture_is_asked_for_the_view_that_lowers_the_focal_lengths_sigma_most():
    """The live intrinsics capture's budget (`core.planning.intrinsics_views`): from five
    views of the twin's main camera (0.02 px of noise), the view asked for lowers the
    focal lengths' σ, and more than one of the views taken again would; a requirement
    the views meet asks for none; fewer than LEAST_VIEWS are refused."""
    from core.planning.intrinsics_views import (
        LEAST_VIEWS,
        advise,
        focal_ppm,
        predict_views,
        quick_model,
    )
    from core.twin.poses import board_views
    from core.twin.rig import default_rig
    from core.twin.scenarios import CALIBRATION_BOARD as board

    model = default_rig().cameras["main"].model
    noise = np.random.default_rng(4)
    views = [model.project(board.object_points() @ rotation.T + translation)
             + noise.normal(0.0, NOISE_PX, (board.point_count, 2))
             for rotation, translation in board_views(model, board, 5,
                                                      np.random.default_rng(3))]
    advice = advise("main", board, views, model.image_size, 1.0)
    assert not advice.met and advice.views == 5 and advice.next_ppm < advice.written_ppm
    assert advice.next_region and advice.next_points.shape == (board.point_count, 2)
    fitted, noise_px = quick_model(board, views, model.image_size)
    again = focal_ppm(predict_views("main", fitted, board, [*views, views[0]], noise_px),
                      "main")
    assert advice.next_ppm < again < advice.written_ppm
    met = advise("main", board, views, model.image_size, 2 * advice.written_ppm)
    assert met.met and met.next_points is None
    assert met.written_ppm == pytest.approx(advice.written_ppm)
    with pytest.raises(ValueError, match="views"):
        advise("main", board, views[:LEAST_VIEWS - 1], model.image_size, 1.0)


def test_the_live_captures_sigma_is_the_one_its_views_calibration_writes():
    """The live capture's budget of ten views (their quick calibration's σ of fx and fy)
    against the σ the joint adjustment writes for the same views and their errors, over
    eight seeds (benchmarks/live_budget.py has twenty: 0.94 and 0.93): written over
    predicted, and error over written, RMS within 0.5-2."""
    from benchmarks.live_budget import calibrated_sigmas, drawn
    from core.planning.sigmas import sigmas
    from core.twin.rig import default_rig

    model = default_rig().cameras["main"].model
    ratio, z = [], []
    for seed in range(8):
        prediction, calibration = calibrated_sigmas(
            drawn(model, 10, np.random.default_rng(seed), NOISE_PX))
        written_sigmas = sigmas(calibration)
        found = calibration.cameras["main"].model.camera_matrix
        for axis, place in (("fx", (0, 0)), ("fy", (1, 1))):
            name = f"intrinsics.main.{axis}"
            ratio.append(written_sigmas[name].value / prediction.sigmas[name].value)
            z.append((found[place] - model.camera_matrix[place]) / written_sigmas[name].value)
    assert 0.5 < np.sqrt(np.mean(np.square(ratio))) < 2, ratio
    assert 0.5 < np.sqrt(np.mean(np.square(z))) < 2, z
