"""The live capture's guidance: coverage, the hint, new poses held still, and the live
detector on the twin's images."""

from __future__ import annotations

import numpy as np
import pytest

from core.detection.points import NotFound, detect_live, detect_target
from core.geometry.kinematics import Pose
from core.procedures.capture_guide import CaptureGuide, is_steady, tilt_direction
from core.twin.rig import default_rig
from devices.cameras.twin import TwinHandheldCamera


def _seen(rotvec_deg, distance_mm=900.0):  # +y turn: the right edge nearer
    """The rig's board before the main camera, turned by `rotvec_deg` about its centre."""
    from scipy.spatial.transform import Rotation

    rig = default_rig()
    camera, target = rig.cameras["main"].model, rig.targets["board"].target
    points = target.object_points()
    centred = points - points.mean(axis=0)
    R = Rotation.from_rotvec(np.radians(rotvec_deg)).as_matrix()
    pose = Pose(R, np.array([0.0, 0.0, distance_mm]))
    return camera.project(pose.apply(centred)), target.pattern_size


@pytest.mark.parametrize("rotvec_deg, direction", [
    ((0, 0, 0), None), ((0, 30, 0), "left"), ((0, -30, 0), "right"),
    ((30, 0, 0), "down"), ((-30, 0, 0), "up")])
def test_which_way_the_board_is_turned(rotvec_deg, direction):
    points, size = _seen(rotvec_deg)
    assert tilt_direction(points, size, 1224) == direction


def test_the_hint_goes_from_the_empty_corners_to_tilts_to_enough():
    """The simulated operator's 20 poses, each held for 3 grabs (steady from the second,
    then the same pose again) and left in 2 moving ones, then the first pose once more:
    each pose is taken once. (Held 12 grabs and moved over 8, as the application's
    camera does, the same walk took 420 grabs: 5 1/2 minutes on the loaded machine.)"""
    camera = TwinHandheldCamera("main", "board", hold_frames=3, move_frames=2)
    guide = CaptureGuide(camera.image_size(), camera.target.pattern_size)
    assert guide.hint().kind == "region" and guide.coverage().covered_fraction == 0
    kinds, previous = [], None
    for _ in range(21 * (3 + 2)):
        try:
            points, _ = detect_live(camera.grab().image, camera.target)
        except NotFound:
            previous = None
            continue
        if is_steady(points, previous) and guide.is_new_pose(points):
            guide.add(points)
            kinds.append(guide.hint().kind)
        previous = points
    assert len(guide.views) == 20  # each of the simulated operator's poses, once
    assert kinds[-1] == "enough" and "region" in kinds and guide.coverage().covered_fraction == 1
    order = [k for i, k in enumerate(kinds) if i == 0 or kinds[i - 1] != k]
    assert order.index("region") < order.index("more") < order.index("enough")
    assert not guide.is_new_pose(guide.views[3] + 2.0)  # the same pose, shaken a little
    guide.remove(0)
    assert len(guide.views) == 19


def test_live_points_are_near_the_measured_ones():
    camera = TwinHandheldCamera("aux1", "board")
    image = camera.grab().image
    rough, ids = detect_live(image, camera.target)
    fine, fine_ids, _ = detect_target(image, camera.target)
    assert np.array_equal(ids, fine_ids)
    assert np.max(np.linalg.norm(rough - fine, axis=1)) < 2.0
    with pytest.raises(NotFound):
        detect_live(np.full((1024, 1280), 110, np.uint8), camera.target)
