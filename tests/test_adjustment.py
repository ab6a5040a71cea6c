"""The joint adjustment's core: its analytic Jacobian against finite differences (every
kind of link, prior and block), its solution on exact observations, and the honesty of
its covariance over seeded noisy runs."""

from __future__ import annotations

import numpy as np
import pytest

from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis, Pose, unit
from core.geometry.targets import Target
from core.procedures.adjustment.covariance import covariance, local_blocks, propagated
from core.procedures.adjustment.links import Placed, Seen, Turned
from core.procedures.adjustment.parameters import AXIS, Intrinsics, State
from core.procedures.adjustment.problem import JointProblem, Observation, Prior, prior_difference
from core.procedures.adjustment.solver import adjust

BOARD = Target("chessboard", (9, 6), 20.0)
CAMERA = CameraModel(np.array([[1500.0, 0, 640.0], [0, 1510.0, 512.0], [0, 0, 1]]),
                     np.array([-0.1, 0.08, 0.001, -0.0005, 0.01]), (1280, 1024))


def _rig(rng, turns=12, reading_noise_deg=0.003):
    """A camera watching a board on a two-axis turntable, from a second camera's frame
    (the reference), with a prior on the camera's pose: every kind of block."""
    truth = State.of({
        "intrinsics cam": Intrinsics.of(CAMERA),
        "pose cam": Pose.identity().perturbed([0.02, -0.6, 0.01, 600.0, -20.0, 300.0]),
        "axis pan": Axis(unit([0.001, -1.0, 0.002]), [5.0, 0.0, 900.0]),
        "axis tilt": Axis(unit([1.0, 0.003, -0.001]), [0.0, 80.0, 905.0]),
        "board": Pose.identity().perturbed([0.1, 0.3, -0.05, -80.0, -60.0, 880.0]),
    })
    observations, readings = [], []
    for k in range(turns):
        pan, tilt = -40.0 + 80.0 * k / (turns - 1), 10.0 * np.sin(k)
        key = f"readings {k}"
        truth.values[key] = rng.normal(0, reading_noise_deg, 2)
        readings.append(key)
        links = (Placed("board"), Turned("axis tilt", tilt, key, 1),
                 Turned("axis pan", pan, key, 0), Seen("pose cam"))
        observations.append(Observation(f"view {k}", "intrinsics cam", BOARD.object_points(),
                                        np.zeros((BOARD.point_count, 2)), links, k, "axis"))
    truth = State.of({**truth.values})
    exact = []
    for o in observations:
        uv = truth["intrinsics cam"].model.project(o.in_camera(truth))
        exact.append(Observation(o.image, o.camera, o.object_points, uv, o.links, o.cluster,
                                 o.role))
    return truth, exact, readings


def _started(truth: State, rng, size=1e-3) -> State:
    return truth.stepped(rng.normal(0, size, truth.size))


def test_the_analytic_jacobian_is_the_derivative():
    rng = np.random.default_rng(1)
    truth, observations, readings = _rig(rng, turns=4)
    state = _started(truth, rng, 1e-2)
    prior = Prior.of("pose cam", truth["pose cam"], np.diag([50.0, 40, 30, 0.5, 0.4, 0.3]))
    problem = JointProblem(observations, [prior], readings)
    noise = {"intrinsics cam": 0.2}
    evaluation = problem.evaluate(state, noise, 0.004, robust=False)
    analytic = evaluation.jacobian.toarray()
    numeric = np.zeros_like(analytic)
    step = 1e-6
    for column in range(state.size):
        change = np.zeros(state.size)
        change[column] = step
        up = problem.evaluate(state.stepped(change), noise, 0.004, robust=False).residuals
        down = problem.evaluate(state.stepped(-change), noise, 0.004, robust=False).residuals
        numeric[:, column] = (up - down) / (2 * step)
    scale = np.abs(numeric).max(axis=0) + 1e-12
    worst = np.abs(analytic - numeric).max(axis=0) / scale
    keys = [b.key for b in state.blocks for _ in range(b.size)]
    assert worst.max() < 1e-4, f"{keys[int(np.argmax(worst))]}: {worst.max():.2e}"
    gram = analytic.T @ analytic  # the information, built an observation at a time
    assert np.allclose(evaluation.information().toarray(), gram, rtol=1e-12,
                       atol=1e-12 * np.abs(gram).max())


def test_exact_observations_give_the_truth_back():
    rng = np.random.default_rng(2)
    truth, observations, readings = _rig(rng, reading_noise_deg=0.0)
    problem = JointProblem(observations, [Prior.of("pose cam", truth["pose cam"],
                                                np.eye(6) * 1e3)], readings)
    solution = adjust(problem, _started(truth, rng), 0.003)
    state = solution.state
    assert np.abs(state["intrinsics cam"].model.camera_matrix
                  - CAMERA.camera_matrix).max() < 1e-4
    assert np.linalg.norm(np.cross(state["axis pan"].direction,
                                   truth["axis pan"].direction)) < 1e-8
    assert state["axis tilt"].distance_to(truth["axis tilt"].point_mm) < 1e-4
    assert np.abs(solution.evaluation.residuals[:-30]).max() < 1e-3


def test_local_unknowns_are_found():
    rng = np.random.default_rng(3)
    truth, observations, readings = _rig(rng, turns=5)
    problem = JointProblem(observations, [], readings)
    local = local_blocks(problem)
    assert set(local) == set(readings)  # one image a shot: its reading errors its own
    assert local["readings 3"] == 3


def test_the_covariance_is_honest_over_seeded_runs():
    """Corner noise of 0.2 px and reading noise of 0.02 deg (enough for the images to
    see it): the errors of the axes, the camera's focal length, a derived distance and a
    reading error, over their one-sigma, have an RMS near 1 (a covariance off by two
    would give 0.5 or 2)."""
    ratios = {"pan direction": [], "tilt point": [], "fx": [], "distance": [], "reading": []}
    for seed in range(24):
        rng = np.random.default_rng(100 + seed)
        truth, observations, readings = _rig(rng, reading_noise_deg=0.02)
        noisy = [Observation(o.image, o.camera, o.object_points,
                             o.points_px + rng.normal(0, 0.2, o.points_px.shape), o.links,
                             o.cluster, o.role) for o in observations]
        problem = JointProblem(noisy, [Prior.of("pose cam", truth["pose cam"], np.eye(6) * 1e3)],
                               readings)
        solution = adjust(problem, _started(truth, rng))
        state = solution.state
        v = covariance(problem, solution)
        pan, tilt = state.columns("axis pan"), state.columns("axis tilt")
        angles = prior_difference(AXIS, truth["axis pan"], state["axis pan"])[:2]
        ratios["pan direction"].append(float(np.sqrt(
            angles @ np.linalg.solve(v.block(pan)[:2, :2], angles) / 2)))
        offsets = prior_difference(AXIS, truth["axis tilt"], state["axis tilt"])[2:]
        ratios["tilt point"].append(float(np.sqrt(
            offsets @ np.linalg.solve(v.block(tilt)[2:, 2:], offsets) / 2)))
        intrinsics = state.columns("intrinsics cam")
        fx_error = state["intrinsics cam"].model.camera_matrix[0, 0] - CAMERA.camera_matrix[0, 0]
        ratios["fx"].append(fx_error / np.sqrt(v.block(intrinsics)[0, 0]))

        def distance(s: State) -> np.ndarray:
            return np.array([s["axis pan"].distance_to(s["pose cam"].t)])

        value, spread = propagated(state, v, distance, ["axis pan", "pose cam"])
        ratios["distance"].append((value[0] - distance(truth)[0]) / np.sqrt(spread[0, 0]))
        reading = state.columns("readings 5")
        ratios["reading"].append((state["readings 5"][0] - truth["readings 5"][0])
                                 / np.sqrt(v.block(reading)[0, 0]))
    for name, values in ratios.items():
        rms = float(np.sqrt(np.mean(np.square(values))))
        assert 0.7 < rms < 1.4, f"{name}: error over sigma RMS {rms:.2f}"


def _shifted_run(seed: int, turns: int = 8, shift_px: float = 0.3):
    """One run of the rig whose images each have their corners shifted together (by
    `shift_px` per coordinate, over 0.1 px of their own): the axes hang on `turns`
    clusters only. The pan axis's errors (its change as `prior_difference` takes it,
    4) and the covariance."""
    rng = np.random.default_rng(seed)
    truth, observations, readings = _rig(rng, turns=turns, reading_noise_deg=0.02)
    noisy = [Observation(o.image, o.camera, o.object_points,
                         o.points_px + rng.normal(0, 0.1, o.points_px.shape)
                         + rng.normal(0, shift_px, 2), o.links, o.cluster, o.role)
             for o in observations]
    problem = JointProblem(noisy, [Prior.of("pose cam", truth["pose cam"], np.eye(6) * 1e3)],
                           readings)
    solution = adjust(problem, _started(truth, rng))
    errors = prior_difference(AXIS, truth["axis pan"], solution.state["axis pan"])
    return errors, covariance(problem, solution), solution.state.columns("axis pan")


def test_a_sigma_from_few_clusters_is_widened_for_its_own_noise():
    """A sandwich estimated from eight images' scores is itself noisy: an error over it
    spreads like Student's t of few degrees of freedom, whose RMS is over 1 (1.25 over
    these 48 runs without the widening). Widened by sqrt(ν / (ν - 2)), the axis's errors
    over their σ have an RMS inside 0.8-1.15 (0.96 measured), and the widening is what
    brings it there."""
    widened, plain = [], []
    for seed in range(48):
        errors, joint, columns = _shifted_run(300 + seed)
        widened += list(errors / np.sqrt(np.diag(joint.block(columns))))
        plain += list(errors / np.sqrt(np.diag(joint.matrix[columns, columns])))
    rms = float(np.sqrt(np.mean(np.square(widened))))
    unwidened = float(np.sqrt(np.mean(np.square(plain))))
    assert 0.8 < rms < 1.15, f"error over the widened sigma RMS {rms:.2f}"
    assert unwidened > rms * 1.1, f"the widening does little: {unwidened:.2f} against {rms:.2f}"


def test_the_degrees_of_freedom_over_the_shared_unknowns_are_the_full_ones():
    """The Gram matrix of the clusters' scores, K = diag(h_c^T C_c h_c) - Q^T H^-1 Q, is
    taken over the shared unknowns alone (the local ones eliminated); its ν equals the
    one over every unknown, here where a shot's reading errors are local to its image,
    and so does the ν of a sum of figures' variances (its K the sum of theirs)."""
    _, joint, _ = _shifted_run(7)
    scores, inverse = joint._scores, joint._inverse
    rng = np.random.default_rng(8)
    through = inverse @ rng.normal(size=(len(inverse), 3))
    groups = [[0], [1], [2], [0, 2]]
    variance, dof = scores.robust_part(through, groups)
    picked = through[scores.columns]
    own = np.add.reduceat(picked * (scores.stretched_twice @ picked), scores.starts)
    weighted = scores.stretched @ picked
    grams = []
    for figure in range(3):
        q = np.zeros((len(inverse), scores.count))
        np.add.at(q, (scores.columns, scores.cluster), weighted[:, figure])
        grams.append(np.diag(own[:, figure]) - q.T @ inverse @ q)
    for k, group in enumerate(groups):
        gram = sum(grams[figure] for figure in group)
        assert dof[k] == pytest.approx(np.trace(gram) ** 2 / np.sum(gram ** 2), rel=1e-6)
    assert variance[3] == pytest.approx(variance[0] + variance[2], rel=1e-12)
    assert dof[3] >= min(dof[0], dof[2])  # a sum of Gram matrices (PSD): never fewer
    assert len(joint._local.order) > 0  # the reading errors: the elimination is exercised


@pytest.mark.parametrize("fixed", [("principal",), ("aspect",)])
def test_fixed_intrinsics_stay_fixed(fixed):
    intrinsics = Intrinsics.of(CAMERA, fix_principal_point="principal" in fixed,
                               fix_aspect_ratio="aspect" in fixed)
    moved = intrinsics.moved(np.ones(intrinsics.size))
    k = moved.model.camera_matrix
    if "principal" in fixed:
        assert (k[0, 2], k[1, 2]) == (640.0, 512.0) and intrinsics.size == 7
    else:
        assert k[0, 0] / k[1, 1] == pytest.approx(1500.0 / 1510.0) and intrinsics.size == 8
