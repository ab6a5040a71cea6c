import numpy as np
import pytest

from core.errors import InputError
from core.geometry.targets import Target


def test_chessboard_points_row_by_row():
    t = Target.from_spec({"type": "chessboard", "grid": [4, 3], "spacing_mm": 10}, "t")
    p = t.object_points()
    assert p.shape == (12, 3)
    np.testing.assert_allclose(p[1], [10, 0, 0])
    np.testing.assert_allclose(p[4], [0, 10, 0])
    np.testing.assert_allclose(p[-1], [30, 20, 0])


def test_asymmetric_grid_as_opencv_samples_place_it():
    t = Target.from_spec({"type": "acircles", "grid": [4, 11], "spacing_mm": 20}, "t")
    p = t.object_points()
    i, j = 3, 2
    np.testing.assert_allclose(p[i * 4 + j], [(2 * j + i % 2) * 20, i * 20, 0])


def test_charuco_ids_follow_opencv_board():
    import cv2

    t = Target.from_spec({"type": "charuco", "grid": [6, 5], "spacing_mm": 30,
                          "marker_mm": 22, "dictionary": "DICT_4X4_50"}, "t")
    assert t.point_count == 20
    board = cv2.aruco.CharucoBoard((6, 5), 30, 22,
                                   cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50))
    opencv = np.asarray(board.getChessboardCorners())
    np.testing.assert_allclose(t.object_points(), opencv - [30, 30, 0], atol=1e-9)


@pytest.mark.parametrize("spec, words", [
    ({"type": "checkers", "grid": [9, 6], "spacing_mm": 1}, "unknown target type"),
    ({"type": "chessboard", "grid": [9], "spacing_mm": 1}, "grid must be two integers"),
    ({"type": "chessboard", "grid": [9, 1], "spacing_mm": 1}, "too small"),
    ({"type": "chessboard", "grid": [9, 6], "spacing_mm": -3}, "spacing_mm must be positive"),
    ({"type": "chessboard", "grid": [9, 6], "spacing_mm": float("inf")},
     "spacing_mm must be positive"),
    ({"type": "circles", "grid": [4, 4], "spacing_mm": 10, "diameter_mm": float("nan")},
     "diameter_mm must be positive"),
    ({"type": "circles", "grid": [4, 4], "spacing_mm": 10, "diameter_mm": 12}, "touch"),
    ({"type": "charuco", "grid": [6, 5], "spacing_mm": 10, "marker_mm": 12}, "smaller than"),
    ({"type": "charuco", "grid": [20, 20], "spacing_mm": 10, "dictionary": "DICT_4X4_50"},
     "too few markers"),
    ({"type": "charuco", "grid": [6, 5], "spacing_mm": 10, "dictionary": "DICT_NOPE"},
     "unknown ArUco dictionary"),
])
def test_bad_target_descriptions_name_the_entry(spec, words):
    with pytest.raises(InputError) as err:
        Target.from_spec(spec, "imageset.yaml: targets.board")
    message = str(err.value).replace("a positive number of millimetres", "positive")
    assert words in message
    assert message.startswith("imageset.yaml: targets.board")
