"""Detection on rendered images with known points: accuracy, partial views, pool, cache."""

from __future__ import annotations

import threading

import cv2
import numpy as np
import pytest

from core.detection.images import DetectionCache, detect_file, detect_files
from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.jobs import run_job
from core.twin.poses import board_views
from core.twin.render import Renderer

LARGE = CameraModel(np.array([[3600.0, 0, 1295.5], [0, 3600.0, 971.5], [0, 0, 1]]),
                    np.array([-0.12, 0.18, 0.0005, -0.0004, 0.0]), (2592, 1944))
SMALL = CameraModel(np.array([[900.0, 0, 399.5], [0, 900.0, 299.5], [0, 0, 1]]),
                    np.array([-0.1, 0.05, 0.0, 0.0, 0.0]), (800, 600))
CHESSBOARD = Target("chessboard", (11, 8), 20.0)
CHARUCO = Target("charuco", (8, 6), 30.0, dictionary="DICT_4X4_50", marker_mm=22.0)


def _render(tmp_path, camera, target, pose, name, rng, noise=1.0):
    image = Renderer(camera, supersample=2).render(target, *pose, blur_sigma_px=0.8,
                                                   noise_std=noise, rng=rng)
    path = tmp_path / name
    cv2.imwrite(str(path), image)
    return path, camera.project(target.object_points() @ pose[0].T + pose[1])


def test_large_image_corners_to_hundredths_of_a_pixel(tmp_path):
    """A 5-megapixel image is searched on a reduced copy and refined at full resolution."""
    rng = np.random.default_rng(4)
    pose = board_views(LARGE, CHESSBOARD, 1, rng)[0]
    path, truth = _render(tmp_path, LARGE, CHESSBOARD, pose, "large.png", rng)
    found = detect_file(path, CHESSBOARD)
    assert found.found and found.image_size == (2592, 1944)
    errors = np.linalg.norm(found.points_px - truth, axis=1)
    errors = min(errors, np.linalg.norm(found.points_px - truth[::-1], axis=1),
                 key=np.mean)  # the 11 x 8 board may be numbered from either end
    assert np.sqrt(np.mean(errors**2)) < 0.05


def test_charuco_partly_out_of_view(tmp_path):
    """A ChArUco board cut by the image border still gives its visible corners, by id."""
    rng = np.random.default_rng(8)
    centre = CHARUCO.object_points().mean(axis=0)
    rotation, _ = cv2.Rodrigues(np.array([0.2, 0.15, 0.05]))
    translation = np.array([210.0, 0.0, 650.0]) - rotation @ centre  # shifted right: cut
    path, truth = _render(tmp_path, SMALL, CHARUCO, (rotation, translation), "cut.png", rng)
    inside = (truth[:, 0] > 5) & (truth[:, 0] < 795)
    assert 0 < inside.sum() < CHARUCO.point_count  # the board really is cut
    found = detect_file(path, CHARUCO)
    assert found.found, found.reason
    assert len(found.ids) >= 0.7 * inside.sum()
    assert set(found.ids) <= set(np.flatnonzero(inside))
    errors = np.linalg.norm(found.points_px - truth[found.ids], axis=1)
    assert errors.max() < 0.3


def test_a_plain_chessboard_cut_by_the_border_is_reported(tmp_path):
    rng = np.random.default_rng(8)
    centre = CHESSBOARD.object_points().mean(axis=0)
    rotation, _ = cv2.Rodrigues(np.array([0.1, -0.1, 0.0]))
    translation = np.array([260.0, 0.0, 700.0]) - rotation @ centre
    path, _ = _render(tmp_path, SMALL, CHESSBOARD, (rotation, translation), "cut.png", rng)
    found = detect_file(path, CHESSBOARD)
    assert not found.found and "no 11x8 chessboard found" in found.reason


@pytest.fixture
def four_images(tmp_path):
    rng = np.random.default_rng(2)
    poses = board_views(SMALL, CHESSBOARD, 4, rng)
    return [_render(tmp_path, SMALL, CHESSBOARD, pose, f"v{k}.png", rng)[0]
            for k, pose in enumerate(poses)]


def test_pool_keeps_order_and_reports_progress(four_images, tmp_path):
    tasks = [(str(p), CHESSBOARD, p.name) for p in four_images]
    progress = []
    pooled = run_job(detect_files(tasks, workers=2), progress.append)
    alone = run_job(detect_files(tasks, workers=1))
    assert [d.image for d in pooled] == [p.name for p in four_images]
    for a, b in zip(pooled, alone, strict=True):
        np.testing.assert_array_equal(a.points_px, b.points_px)
    assert progress[-1].done == progress[-1].total == 4


def test_pool_from_a_worker_thread(four_images):
    """As the desktop application runs it: the job on a thread, the pool from a fork server."""
    tasks = [(str(p), CHESSBOARD, p.name) for p in four_images]
    results = []
    thread = threading.Thread(target=lambda: results.append(run_job(detect_files(tasks,
                                                                                 workers=2))))
    thread.start()
    thread.join(timeout=120)
    assert not thread.is_alive()
    assert all(d.found for d in results[0])


def test_cache_is_keyed_by_content_and_target(four_images, tmp_path):
    cache = str(tmp_path / "cache")
    first = detect_file(four_images[0], CHESSBOARD, cache)
    again = detect_file(four_images[0], CHESSBOARD, cache)
    assert not first.cached and again.cached
    np.testing.assert_array_equal(first.points_px, again.points_px)
    other_target = Target("chessboard", (11, 8), 25.0)
    assert not detect_file(four_images[0], other_target, cache).cached
    second = detect_file(four_images[1], CHESSBOARD, cache)
    four_images[0].write_bytes(four_images[1].read_bytes())  # same name, v1's content
    changed = detect_file(four_images[0], CHESSBOARD, cache)
    assert changed.cached  # keyed by content: v1's result, not v0's
    np.testing.assert_array_equal(changed.points_px, second.points_px)
    assert len(list(DetectionCache(cache).folder.glob("*.json"))) == 3


def test_cache_keeps_each_points_sigma_scale(tmp_path):
    """A detection's sigma scales come back from the cache as they were, and one made
    without them (None: every point clean) comes back without them."""
    from core.detection.images import Detection

    cache = DetectionCache(tmp_path / "cache")
    board = Target("chessboard", (3, 2), 10.0)
    points = np.arange(12.0).reshape(6, 2)
    for scale, digest in ((np.array([1.0, 1.0, 4.5, 1.0, 1.0, 2.25]), "a" * 64), (None, "b" * 64)):
        cache.put(digest, board, Detection("x.png", True, "", (64, 48), points, np.arange(6),
                                           sigma_scale=scale))
        back = cache.get(digest, board, "x.png")
        assert back.cached and (back.sigma_scale is None) == (scale is None)
        np.testing.assert_array_equal(back.point_sigma_scale(),
                                      np.ones(6) if scale is None else scale)


def test_cancel_between_images(four_images):
    tasks = [(str(p), CHESSBOARD, p.name) for p in four_images]
    job = detect_files(tasks, workers=1)
    next(job)
    next(job)
    job.close()  # what run_job does when asked to stop
    with pytest.raises(StopIteration):
        next(job)


@pytest.mark.parametrize("roll_deg", [0.0, 90.0, 175.0, -100.0])
def test_corners_numbered_the_same_however_the_board_is_turned(tmp_path, roll_deg):
    """Point 0 is the corner whose diagonal square is black, whichever way the corners come:
    the truth's order is kept and its reverse is turned back."""
    from core.detection.points import _turned_over

    rng = np.random.default_rng(1)
    centre = CHESSBOARD.object_points().mean(axis=0)
    rotation, _ = cv2.Rodrigues(np.array([0.15, -0.1, np.radians(roll_deg)]))
    translation = np.array([0.0, 0.0, 700.0]) - rotation @ centre
    path, truth = _render(tmp_path, SMALL, CHESSBOARD, (rotation, translation), "turned.png",
                          rng)
    found = detect_file(path, CHESSBOARD)
    assert found.found
    assert np.abs(found.points_px - truth).max() < 0.2
    gray = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    assert not _turned_over(gray, truth, CHESSBOARD)
    assert _turned_over(gray, truth[::-1], CHESSBOARD)


def test_corners_of_a_turning_view_are_unbiased():
    """Corners are where the board's edges cross, however obliquely the board is seen.

    The camera turns -10..10 degrees before a static board (the offset sweep); on
    noise-free renders (rounded to grey levels) the corners must match the projected truth
    to 0.012 px RMS (0.0034 px here, 0.008 px when the twin blurred the pixels rather than
    the image before them), and the pattern must not roll with the turn: a roll
    of 2e-5 rad per rad of pan tilts the pan axis fitted from the sweep by about its own
    sigma. cornerSubPix gave 0.021 px and 6.8e-5 rad/rad on these renders."""
    from core.detection.points import detect_target

    board = Target("chessboard", (11, 8), 15.0)
    renderer = Renderer(SMALL, supersample=3)
    centre = board.object_points().mean(axis=0)
    facing, _ = cv2.Rodrigues(np.array([0.05, 0.3, 0.02]))
    position = np.array([30.0, -20.0, 600.0])
    pans, rolls, squares = np.arange(-10.0, 10.5, 2.0), [], []
    for pan in pans:
        turn, _ = cv2.Rodrigues(np.array([0.0, np.radians(pan), 0.0]))
        rotation = turn.T @ facing  # the camera turned by `pan` about its y axis
        translation = turn.T @ (position + np.array([40.0, 0.0, 0.0])) - rotation @ centre
        image = renderer.render(board, rotation, translation, blur_sigma_px=0.6)
        truth = SMALL.project(board.object_points() @ rotation.T + translation)
        found, ids, _ = detect_target(image, board)
        error = found - truth[ids]
        squares.append(np.mean(error ** 2))
        spread = truth[ids] - truth[ids].mean(axis=0)
        linear, *_ = np.linalg.lstsq(spread, error - error.mean(axis=0), rcond=None)
        rolls.append((linear[1, 0] - linear[0, 1]) / 2)
    assert np.sqrt(np.mean(squares)) < 0.012
    assert abs(np.polyfit(np.radians(pans), rolls, 1)[0]) < 1e-5


def _board_image(tmp_path) -> np.ndarray:
    """The 11x8 board of the size tests, rendered to a file and read back in grey."""
    rng = np.random.default_rng(3)
    pose = board_views(SMALL, CHESSBOARD, 1, rng)[0]
    path, _ = _render(tmp_path, SMALL, CHESSBOARD, pose, "board.png", rng)
    return cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)


@pytest.fixture
def searched(monkeypatch) -> list[tuple[int, int]]:
    """The shapes of the copies detect_target searches, in order, as it searches them."""
    from core.detection import points

    shapes = []
    finders = points._found

    def recorded(image, target, *rest):
        shapes.append(image.shape)
        return finders(image, target, *rest)

    monkeypatch.setattr(points, "_found", recorded)
    return shapes


def test_a_board_of_another_size_is_named_at_once(tmp_path):
    """A 9x6 declared where the board is 11x8: its size said (OpenCV's adaptive finder
    alone spent 7 s an image looking for the 9x6)."""
    from core.detection.points import NotFound, detect_target

    gray = _board_image(tmp_path)
    for declared, shown in (((9, 6), "11x8"), ((9, 12), "8x11")):
        with pytest.raises(NotFound, match=f"the one in view shows {shown} inner corners"):
            detect_target(gray, Target("chessboard", declared, 20.0))


def test_a_board_turned_away_is_looked_for_at_half_size(monkeypatch):
    """The twin's board nearly edge-on and from behind, as an auxiliary camera sees it at
    most readings of an axes sweep (1280 x 1024 px): not found, and the sector-based
    finder's look for a chessboard of any size made on the copy at half size (on the
    full image it took 0.26 s of the 0.3 s of each such image, 30 s of the detection of
    an axes sequence); a board of another size in such an image is still named from it."""
    from benchmarks.detection_speed import turned_away
    from core.detection.points import NotFound, detect_target
    from core.twin.rig import default_rig

    camera = default_rig().cameras["aux1"].model
    looked_at = []
    look = cv2.findChessboardCornersSBWithMeta

    def recorded(image, *args, **kwargs):
        looked_at.append(image.shape)
        return look(image, *args, **kwargs)

    monkeypatch.setattr(cv2, "findChessboardCornersSBWithMeta", recorded)
    rng = np.random.default_rng(5)
    renderer = Renderer(camera, supersample=1)
    for degrees in (87.0, 180.0):
        gray = renderer.render(CHESSBOARD, *turned_away(camera, CHESSBOARD, degrees),
                               blur_sigma_px=0.6, noise_std=1.5, rng=rng)
        with pytest.raises(NotFound, match="no 11x8 chessboard found"):
            detect_target(gray, CHESSBOARD)
    gray = renderer.render(CHESSBOARD, *board_views(camera, CHESSBOARD, 1, rng)[0],
                           blur_sigma_px=0.6, noise_std=1.5, rng=rng)
    with pytest.raises(NotFound, match="the one in view shows 11x8 inner corners"):
        detect_target(gray, Target("chessboard", (9, 6), 20.0))
    assert looked_at and set(looked_at) == {(512, 640)}


def test_a_board_of_another_size_in_a_large_image_is_named_from_its_reduced_copy(
        tmp_path, searched):
    """A 9x6 declared where an 11x8 board is in a 2400 x 1800 image: its size said from
    the reduced copy, without the search at full resolution, which would see the same
    board (3.5 s of the sector-based finder alone on 4000 x 3000 px, over 30 s in all on
    one such image)."""
    from core.detection import points

    gray = cv2.resize(_board_image(tmp_path), (2400, 1800))
    with pytest.raises(points.NotFound, match="the one in view shows 11x8 inner corners"):
        points.detect_target(gray, Target("chessboard", (9, 6), 20.0))
    assert searched == [(900, 1200)]


def test_a_large_image_without_saddles_is_decided_on_its_reduced_copy(searched):
    """A lens cap (flat dark, sensor noise of 2 grey levels), a black image and white
    noise of 0 to 255 grey levels, of 4000 x 3000 px: no board, said from the reduced
    copy alone, as the full image shows no saddle points standing out from its noise
    (the search at full resolution took 3 to 4.5 s on such images)."""
    from core.detection import points

    rng = np.random.default_rng(31)
    for gray in (np.clip(rng.normal(6, 2, (3000, 4000)), 0, 255).astype(np.uint8),
                 np.zeros((3000, 4000), np.uint8),
                 rng.integers(0, 256, (3000, 4000), dtype=np.uint8)):
        searched.clear()
        with pytest.raises(points.NotFound, match="no 9x6 chessboard found"):
            points.detect_target(gray, Target("chessboard", (9, 6), 25.0))
        assert searched == [(750, 1000)]


def test_a_board_too_small_for_the_reduced_copy_is_found_at_full_resolution(searched):
    """A 9x6 board of squares of 11.5 px in a 4000 x 3000 image (under 3 px in the
    reduced copy, where no finder sees it), and one of 14.3 px at an exposure of 0.3 (a
    contrast of about 60 grey levels): their corners are saddles enough for the search
    at full resolution, which finds them to 0.2 px in the part of the image around them
    (the whole image was searched before: 3.3 CPU s for the dimmer board, 0.55 s now)."""
    from core.detection import points

    board = Target("chessboard", (9, 6), 25.0)
    camera = CameraModel(np.array([[4800.0, 0, 1999.5], [0, 4800.0, 1499.5], [0, 0, 1]]),
                         np.zeros(5), (4000, 3000))
    rng = np.random.default_rng(5)
    for exposure in (1.0, 0.3):
        pose = board_views(camera, board, 1, rng, fill=(0.03, 0.03))[0]
        gray = Renderer(camera, supersample=1).render(board, *pose, blur_sigma_px=0.6,
                                                      noise_std=1.5, rng=rng,
                                                      exposure=exposure)
        truth = camera.project(board.object_points() @ pose[0].T + pose[1])
        searched.clear()
        found = points.detect_target(gray, board)
        assert searched[0] == (750, 1000) and len(searched) == 2
        assert searched[1][0] * searched[1][1] < 0.02 * 3000 * 4000  # the board's part
        assert np.linalg.norm(found.points_px - truth, axis=1).max() < 0.2


def _centred_camera(width: int, height: int) -> CameraModel:
    """A camera of `width` x `height` px without distortion, its focal length 1.2 times
    its width, its principal point at the image's centre."""
    return CameraModel(np.array([[1.2 * width, 0, width / 2 - 0.5],
                                 [0, 1.2 * width, height / 2 - 0.5], [0, 0, 1]]),
                       np.zeros(5), (width, height))


def test_a_board_seen_from_behind_is_decided_by_its_saddle_points(searched, monkeypatch):
    """Blank paper on a grey background (a rig's camera at a turntable reading where it
    sees the board's back), at 1224 x 1025 and 4000 x 3000 px: the paper's edges make
    hundreds of points stand out as strongly as a corner would, but only its four corners
    are saddles as a chessboard's are, so no finder looks (before: the sector-based
    finder looked on every copy, and at 4000 x 3000 the full image was searched too)."""
    from core.detection import points

    def looked(*_):
        raise AssertionError("a finder looked for a chessboard on blank paper")

    monkeypatch.setattr(points, "_chessboard_in_view", looked)
    board = Target("chessboard", (9, 6), 25.0)
    behind = np.diag([-1.0, 1.0, -1.0])  # turned half round about its own y axis
    for width, height in ((1224, 1025), (4000, 3000)):
        camera = _centred_camera(width, height)
        centre = board.object_points().mean(axis=0)
        translation = np.array([0.0, 0.0, 900.0]) - behind @ centre
        gray = Renderer(camera, supersample=1).render(
            board, behind, translation, blur_sigma_px=0.6, noise_std=1.5,
            rng=np.random.default_rng(3))
        assert np.ptp(gray) > 100  # the paper is in view
        searched.clear()
        with pytest.raises(points.NotFound, match="no 9x6 chessboard found"):
            points.detect_target(gray, board)
        assert searched == ([(1025, 1224)] if width == 1224 else [(750, 1000)])


def test_a_false_board_beside_one_seen_edge_on_is_not_looked_at_again(monkeypatch):
    """A 9x6 board turned 89.5 degrees from facing a 1224 x 1025 camera (a sliver): the
    sector-based finder's look at half size may show a 3 x 3 board spread over the grey
    beside it (it did in 2 of 5 looks at one such image: OpenCV's threads), none of whose
    corners is a saddle point of the image; it is not taken for a part of the board, and
    the whole image is not looked at again (0.18 s of the 0.2 s the image cost)."""
    from core.detection import points

    looked = []
    false_board = np.array([[103.5, 290.7], [305.7, 226.9], [367.8, 189.4], [306.0, 378.6],
                            [385.8, 302.1], [412.3, 260.2], [440.5, 424.8], [436.8, 362.0],
                            [468.1, 304.5]], np.float32).reshape(-1, 1, 2)  # as it showed

    def seen(image, *_, **__):
        looked.append(image.shape)
        return True, false_board, np.zeros((3, 3), np.int32)

    monkeypatch.setattr(cv2, "findChessboardCornersSBWithMeta", seen)
    board = Target("chessboard", (9, 6), 25.0)
    width, height = 1224, 1025
    camera = _centred_camera(width, height)
    points_mm = board.object_points()
    width_mm = np.ptp(points_mm[:, 0]) + 2 * board.spacing_mm
    turn = np.radians(89.5)
    rotation = np.array([[np.cos(turn), 0, np.sin(turn)], [0, 1, 0],
                         [-np.sin(turn), 0, np.cos(turn)]])
    distance = camera.camera_matrix[0, 0] * width_mm / (0.5 * width)
    translation = np.array([0.0, 0.0, distance]) - rotation @ points_mm.mean(axis=0)
    gray = Renderer(camera, supersample=1).render(board, rotation, translation,
                                                  blur_sigma_px=0.6, noise_std=1.5,
                                                  rng=np.random.default_rng(7))
    with pytest.raises(points.NotFound, match="no 9x6 chessboard found"):
        points.detect_target(gray, board)
    assert looked == [(512, 612)]


def test_a_board_of_fewer_corners_than_declared_is_searched_then_named(tmp_path):
    """A 12x9, 11x9 or 12x8 declared where the board is 11x8: the sector finder's smaller
    board does not end the search at once (it may be a part of the declared board, broken
    up by glare or code dots, which the classic finder then finds whole); when the classic
    finder does not find the declared board either, the size in view is said."""
    from core.detection.points import NotFound, detect_target

    gray = _board_image(tmp_path)
    for declared in ((12, 9), (11, 9)):
        with pytest.raises(NotFound, match="the one in view shows 11x8 inner corners"):
            detect_target(gray, Target("chessboard", declared, 20.0))
    # Declared a column larger, the classic finder takes the board's border for its last
    # column; every corner there is found poorly (not where two edges cross), and said.
    with pytest.raises(NotFound, match="edge of the grid found are where the board's border "
                       "meets its squares; the board in view has 11x8 inner corners"):
        detect_target(gray, Target("chessboard", (12, 8), 20.0))


HIGHLIGHTS = {62: 7.16, 54: 6.94, 51: 4.2}  # corner: radius px, of the shaded board's


def _shaded_board_with_highlights(darkest: float, widened: float = 1.0):
    """The 11x8 board lit from `darkest` (left) to 1.4 (right) times, and highlights on
    three of its corners (HIGHLIGHTS, their radii `widened` times): the image and the
    true corners px."""
    rng = np.random.default_rng(3)
    pose = board_views(SMALL, CHESSBOARD, 1, rng)[0]
    image = Renderer(SMALL, supersample=2).render(CHESSBOARD, *pose, blur_sigma_px=0.8,
                                                  noise_std=1.0, rng=rng)
    truth = SMALL.project(CHESSBOARD.object_points() @ pose[0].T + pose[1])
    v, u = np.mgrid[0:image.shape[0], 0:image.shape[1]]
    lit = image * (darkest + (1.4 - darkest) * u / image.shape[1])
    for corner, radius in HIGHLIGHTS.items():
        du, dv = u - truth[corner, 0], v - truth[corner, 1]
        lit = lit + 300 * np.exp(-(du**2 + dv**2) / (2 * (widened * radius) ** 2))
    return np.clip(lit, 0, 255).astype(np.uint8), truth


def test_a_board_broken_up_for_the_sector_finder_is_found_whole():
    """Shading (the light falling from 1.4 to 0.2 across the image) and three highlights
    on corners: plain thresholds find no board and the sector finder sees only a 10x8
    part of it; the classic finder with adaptive thresholds, which that part does not
    stop, finds the whole 11x8 (before the partial-board change: "no 11x8 chessboard
    found: the one in view shows 10x8 inner corners")."""
    from core.detection.points import detect_target

    gray, truth = _shaded_board_with_highlights(darkest=0.2)
    assert not cv2.findChessboardCorners(gray, CHESSBOARD.pattern_size, flags=0)[0]
    seen, _, layout = cv2.findChessboardCornersSBWithMeta(
        gray, (3, 3), flags=cv2.CALIB_CB_NORMALIZE_IMAGE | cv2.CALIB_CB_LARGER)
    assert seen and layout.size < CHESSBOARD.point_count  # only a part, for this finder
    found = detect_target(gray, CHESSBOARD)
    assert np.array_equal(found.ids, np.arange(CHESSBOARD.point_count))
    clean = ~np.isin(found.ids, list(HIGHLIGHTS))
    error = np.linalg.norm(found.points_px - truth, axis=1)
    assert error[clean].max() < 0.1


def test_corners_a_highlight_moves_off_their_rows_do_not_cost_the_view():
    """Wider highlights (1.3 times) on the darker shaded board move two corners pixels
    off their rows; their sigma scales say so, and the grid check judges the rows by the
    well found corners (before: "the grid found is irregular (a point is off its row):
    rejected", the view lost)."""
    from core.detection.points import detect_target
    from core.detection.refinement import POOR_POINT_SCALE

    gray, truth = _shaded_board_with_highlights(darkest=0.1, widened=1.3)
    found = detect_target(gray, CHESSBOARD)
    error = np.linalg.norm(found.points_px - truth[found.ids], axis=1)
    poor = found.sigma_scale > POOR_POINT_SCALE
    assert error[poor].max() > 1.0  # the case: corners off their rows by pixels
    assert set(found.ids[poor]) <= set(HIGHLIGHTS)
    assert np.all(poor | (error < 0.2))  # the third highlight's corner: 0.12 px, not marked
    assert error[~np.isin(found.ids, list(HIGHLIGHTS))].max() < 0.1


def test_a_corner_under_glare_is_kept_and_marked_as_found_less_well():
    """A highlight saturating one corner (its saddle fit is no saddle there) neither loses
    the view nor moves the other corners: that corner is refined by the fallbacks and its
    sigma scale says it was found less well; the clean corners' is 1. Before the
    fallbacks the view was lost ("1 of the 54 corners are not where two edges cross")."""
    from core.detection.points import detect_target

    board = Target("chessboard", (9, 6), 20.0)
    rng = np.random.default_rng(5)
    rotation, _ = cv2.Rodrigues(np.array([0.25, -0.2, 0.05]))
    translation = np.array([0.0, 0.0, 600.0]) - rotation @ board.object_points().mean(axis=0)
    image = Renderer(SMALL, supersample=2).render(board, rotation, translation,
                                                  blur_sigma_px=0.8, noise_std=1.0, rng=rng)
    truth = SMALL.project(board.object_points() @ rotation.T + translation)
    clean = detect_target(image, board)
    assert np.all(clean.sigma_scale == 1.0)
    glared = 20
    v, u = np.mgrid[0:image.shape[0], 0:image.shape[1]]
    spot = 600 * np.exp(-((u - truth[glared, 0]) ** 2 + (v - truth[glared, 1]) ** 2) / 18)
    found = detect_target(np.clip(image + spot, 0, 255).astype(np.uint8), board)
    assert np.array_equal(found.ids, clean.ids)
    error = np.linalg.norm(found.points_px - truth[found.ids], axis=1)
    others = found.ids != glared
    assert found.sigma_scale[~others][0] > 2.0 and error[~others][0] < 1.0
    assert np.all(found.sigma_scale[others] == 1.0) and error[others].max() < 0.05


@pytest.mark.parametrize("sequential", [False, True], ids=["joint", "sequential"])
def test_glare_on_corners_loses_no_view_and_moves_no_intrinsics(rendered, tmp_path,
                                                                 sequential):
    """The twin's 15 intrinsics views with highlights on 4 random corners of each: every
    view is kept, and the intrinsics are as good as on the clean set (within 0.1 px in
    fx, fy and 0.3 px in cx, cy of the truth; the clean set: 0.009, 0.007, 0.014, 0.079):
    the intrinsics step leaves the poorly found corners out of its fit, the joint
    adjustment weighs them by their sigma scale. Seen on this set before: 8 views kept
    (the others lost, "N of the 88 corners are not where two edges cross"); every corner
    kept at full weight: 0.84 px off in fx, 1.85 px in cx (joint), 4.6 and 9.2 px
    (intrinsics step alone)."""
    import yaml

    from app.cli.main import main
    from core.geometry.camera import CameraModel
    from tests.conftest import copied

    folder = copied(rendered("intrinsics", 2), tmp_path)
    truth = yaml.safe_load((folder / "truth.yaml").read_text())
    true = truth["cameras"]["main"]
    model = CameraModel(np.array(true["camera_matrix"]), np.array(true["dist_coeffs"]),
                        tuple(true["image_size"]))
    board = Target("chessboard", (11, 8), 15.0)
    rng = np.random.default_rng(1)
    for frame in truth["frames"]:
        pose = frame["board_in_camera"]
        uv = model.project(board.object_points() @ np.array(pose["R"]).T + pose["t"])
        gray = cv2.imread(str(folder / frame["image"]), cv2.IMREAD_GRAYSCALE).astype(float)
        v, u = np.mgrid[0:gray.shape[0], 0:gray.shape[1]]
        for k in rng.choice(len(uv), 4, replace=False):
            off, size = rng.uniform(-2.5, 2.5, 2), rng.uniform(2, 3.5)
            height = rng.uniform(300, 800)
            gray += height * np.exp(-((u - uv[k, 0] - off[0]) ** 2
                                      + (v - uv[k, 1] - off[1]) ** 2) / (2 * size ** 2))
        cv2.imwrite(str(folder / frame["image"]), np.clip(gray, 0, 255).astype(np.uint8))
    out = tmp_path / "calibration.yaml"
    options = ["--sequential"] if sequential else []
    assert main(["intrinsics", str(folder / "imageset.yaml"), "-o", str(out), "-q",
                 "--no-cache", *options]) == 0
    camera = yaml.safe_load(out.read_text())["cameras"]["main"]
    assert camera["views_used"] == 15
    k, k_true = np.array(camera["camera_matrix"]), np.array(true["camera_matrix"])
    assert abs(k[0, 0] - k_true[0, 0]) < 0.1 and abs(k[1, 1] - k_true[1, 1]) < 0.1
    assert abs(k[0, 2] - k_true[0, 2]) < 0.3 and abs(k[1, 2] - k_true[1, 2]) < 0.3


def _refusing(name: str):
    def refuse(*args, **kwargs):
        raise AssertionError(f"{name} ran")
    return refuse


@pytest.mark.parametrize("scene", ["noise", "black", "lens cap"])
def test_an_image_without_saddle_points_is_decided_by_the_quick_tests(monkeypatch, scene):
    """Noise, black or a lens cap (1224 x 1025 px): too few saddle points for a chessboard
    of any size, so neither the sector-based nor the classic finder looks (they took
    0.2-0.3 s of the 0.2-0.4 s such an image cost); NotFound says there is no board."""
    import cv2

    from core.detection.points import NotFound, detect_target

    rng = np.random.default_rng(5)
    image = {"noise": rng.integers(0, 256, (1025, 1224), dtype=np.uint8),
             "black": np.full((1025, 1224), 3, np.uint8),
             "lens cap": rng.normal(20, 2, (1025, 1224)).clip(0, 255).astype(np.uint8)}[scene]
    for finder in ("findChessboardCornersSBWithMeta", "findChessboardCornersSB",
                   "findChessboardCorners"):
        monkeypatch.setattr(cv2, finder, _refusing(finder))
    with pytest.raises(NotFound, match="no 9x6 chessboard found"):
        detect_target(image, Target("chessboard", (9, 6), 25.0))


def test_a_circle_grid_is_not_searched_among_fewer_blobs_than_its_dots(monkeypatch):
    """A black 4000 x 3000 image: the blob detectors find nothing, and the grid search over
    nothing (1.4 of its 2.5 s) is not made."""
    import cv2

    from core.detection.points import NotFound, detect_target

    monkeypatch.setattr(cv2, "findCirclesGrid", _refusing("findCirclesGrid"))
    with pytest.raises(NotFound, match="no 7x7 circles grid found"):
        detect_target(np.full((3000, 4000), 3, np.uint8),
                      Target("circles", (7, 7), 15.0, diameter_mm=7.5))


# The state of benchmarks/detection_speed.py's random generator (seed 31) as it draws the
# 4000 x 3000 scenes of the asymmetric grid: its chessboard of another size there was
# taken for the grid
ACIRCLES_SCENES_STATE = {"bit_generator": "PCG64", "state": {
    "state": 130880847562859188548587178685121642573,
    "inc": 107090353359002252723118071224206516545}, "has_uint32": 1, "uinteger": 498795170}


def test_a_chessboard_is_not_taken_for_an_asymmetric_circle_grid():
    """A chessboard's black squares lie as an asymmetric grid's dots do: the 11x8 board
    of the no-board benchmark (4000 x 3000 px, cut by the frame), where a 4x11
    asymmetric grid is declared, is refused, saying that the dots touch (OpenCV's grid
    search had found the grid among its squares); the grid itself, in the same scenes,
    is found."""
    from benchmarks.detection_speed import NO_BOARD_TARGETS, no_board_scenes
    from core.detection.points import NotFound, detect_target

    declared = NO_BOARD_TARGETS["acircles 4x11"]
    rng = np.random.default_rng()
    rng.bit_generator.state = ACIRCLES_SCENES_STATE
    scenes = no_board_scenes(4000, 3000, declared, rng)
    with pytest.raises(NotFound, match="touch their neighbours"):
        detect_target(scenes["other chessboard"], declared)
    assert len(detect_target(scenes["with its board"], declared).points_px) == 44


def test_a_detection_does_not_depend_on_what_opencv_drew_before(rendered):
    """A view of the twin's board with a highlight that only OpenCV's sector-based
    finder finds, whose search draws from OpenCV's random generator: detected after the
    generator was left in different states (as by the images a process detected before),
    it gives the same corners every time (before, it was not found after the first of
    these two states and found after the second)."""
    from core.detection.points import NotFound, detect_target
    from core.formats.imageset import load_imageset
    from core.twin.photographic import Effects

    folder = rendered("intrinsics", 21, effects=Effects(glare_count=1, glare_peak=200.0))
    board = next(iter(load_imageset(folder).targets.values()))
    gray = cv2.imread(str(folder / "img" / "intrinsics_main_006.png"), cv2.IMREAD_GRAYSCALE)
    assert not cv2.findChessboardCorners(gray, board.pattern_size)[0]
    results = []
    for state in (0, 1):
        cv2.setRNGSeed(state)
        try:
            results.append(detect_target(gray, board).points_px)
        except NotFound as exc:
            results.append(str(exc))
    assert all(isinstance(r, np.ndarray) for r in results)
    assert all(np.array_equal(r, results[0]) for r in results)
