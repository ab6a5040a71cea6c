"""Kinematics against first principles (MATH.md section 2)."""

import numpy as np

from core.geometry.kinematics import (
    Axis,
    Pose,
    miss_distance_mm,
    rotation_about,
    skew_angle_deg,
    turntable_motion,
)


def _unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def test_a_point_turned_about_an_arbitrary_axis():
    """From first principles: keep the component along the axis, rotate the rest in the
    plane perpendicular to it, by the angle, right-handed."""
    rng = np.random.default_rng(0)
    for _ in range(20):
        n, o, p = _unit(rng.normal(size=3)), rng.normal(0, 100, 3), rng.normal(0, 100, 3)
        theta = rng.uniform(-np.pi, np.pi)
        r = p - o
        along = (r @ n) * n
        perp = r - along
        expected = o + along + np.cos(theta) * perp + np.sin(theta) * np.cross(n, perp)
        turned = Axis(n, o).motion(np.degrees(theta)).apply(p)
        np.testing.assert_allclose(turned, expected, atol=1e-9)
        assert abs(Axis(n, o).distance_to(turned) - np.linalg.norm(perp)) < 1e-9


def test_right_handed_about_z():
    np.testing.assert_allclose(rotation_about([0, 0, 1], np.pi / 2) @ [1, 0, 0], [0, 1, 0],
                               atol=1e-12)


def test_points_on_the_axis_stay():
    axis = Axis(_unit([1, 2, 3]), [10, -5, 7])
    for s in (-100.0, 0.0, 250.0):
        p = axis.point_mm + s * axis.direction
        np.testing.assert_allclose(axis.motion(33).apply(p), p, atol=1e-9)


def test_two_axis_composition_both_ways():
    """M = Rot(n1, o1, α) ∘ Rot(n2, o2, β) equals Rot(n2', o2', β) ∘ Rot(n1, o1, α) with the
    tilt axis carried by the pan stage."""
    rng = np.random.default_rng(1)
    pan = Axis(_unit([0.002, -1, 0.001]), [-26.5, 40, -77.6])
    tilt = Axis(_unit([1, 0.003, -0.002]), [0, 30, -75])
    for _ in range(10):
        alpha, beta = rng.uniform(-180, 180), rng.uniform(-60, 60)
        first = turntable_motion(pan, tilt, alpha, beta)
        carried = tilt.moved(pan.motion(alpha))  # n2' = R(n1, α) n2, o2' = Rot(o2)
        second = pan.motion(alpha).then(carried.motion(beta))
        np.testing.assert_allclose(first.R, second.R, atol=1e-12)
        np.testing.assert_allclose(first.t, second.t, atol=1e-9)
        p = rng.normal(0, 200, 3)  # and a point, turned step by step
        step = pan.motion(alpha).apply(tilt.motion(beta).apply(p))
        np.testing.assert_allclose(first.apply(p), step, atol=1e-9)


def test_pose_algebra():
    rng = np.random.default_rng(2)
    a = Pose(rotation_about(_unit(rng.normal(size=3)), 0.7), rng.normal(0, 50, 3))
    b = Pose(rotation_about(_unit(rng.normal(size=3)), -1.2), rng.normal(0, 50, 3))
    p = rng.normal(0, 100, (5, 3))
    np.testing.assert_allclose(a.then(b).apply(p), b.apply(a.apply(p)), atol=1e-9)
    np.testing.assert_allclose(a.inverse().apply(a.apply(p)), p, atol=1e-9)


def test_axis_in_another_frame_and_diagnostics():
    axis = Axis([0, 0, 1], [5, 0, 0])
    moved = axis.moved(Pose(rotation_about([0, 0, 1], np.pi / 2), [0, 0, 10]))
    np.testing.assert_allclose(moved.direction, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(moved.normalized().point_mm, [0, 5, 0], atol=1e-12)
    x_axis = Axis([1, 0, 0], [0, 0, 3])
    assert abs(miss_distance_mm(Axis([0, 1, 0], [0, 0, 0]), x_axis) - 3) < 1e-12
    tilted = Axis(_unit([1, 0, np.tan(np.radians(0.2))]), [0, 0, 0])
    assert abs(skew_angle_deg(Axis([0, 0, 1], [0, 0, 0]), tilted) - 0.2) < 1e-9
