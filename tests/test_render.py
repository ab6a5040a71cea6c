"""The digital twin's renderer and board poses: OpenCV's detectors must find the truth."""

import cv2
import numpy as np
import pytest

from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.twin.poses import board_views
from core.twin.render import Renderer

SUBPIX = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, 100, 1e-4)


@pytest.fixture(scope="module")
def camera() -> CameraModel:
    k = np.array([[1400.0, 0.0, 641.3], [0.0, 1398.0, 509.2], [0.0, 0.0, 1.0]])
    return CameraModel(k, [-0.2, 0.1, 1e-3, -5e-4, 0.0], (1280, 1024))


@pytest.fixture(scope="module")
def renderer(camera) -> Renderer:
    return Renderer(camera, supersample=3)  # a few seconds: shared by the module


def truth(camera: CameraModel, target: Target, R: np.ndarray, t: np.ndarray) -> np.ndarray:
    return camera.project(target.object_points() @ R.T + t)


def rms(errors: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum(errors**2, axis=1))))


def test_chessboard_corners_match_projected_truth(camera, renderer):
    """cornerSubPix finds the rendered corners where the model projects them.

    The render has the blur of real optics (sigma 1 px). On perfectly sharp edges
    cornerSubPix itself is biased towards pixel centres by up to 0.08 px, which puts
    the RMS at about 0.05 px whatever the renderer does.
    """
    target = Target("chessboard", (9, 6), 20.0)
    cols, rows = target.pattern_size
    errors = []
    for R, t in board_views(camera, target, 6, np.random.default_rng(11)):
        image = renderer.render(target, R, t, blur_sigma_px=1.0)
        found, corners = cv2.findChessboardCorners(image, target.pattern_size)
        assert found
        grid = corners.reshape(rows, cols, 2)
        square = min(np.linalg.norm(np.diff(grid, axis=0), axis=2).min(),
                     np.linalg.norm(np.diff(grid, axis=1), axis=2).min())
        half = max(3, int(0.25 * square))
        corners = cv2.cornerSubPix(image, corners, (half, half), (-1, -1), SUBPIX)
        errors.append(corners.reshape(-1, 2) - truth(camera, target, R, t))
    errors = np.vstack(errors)
    assert np.abs(errors).max() < 0.15  # same order as ours, no stray corner
    assert rms(errors) < 0.05


@pytest.mark.parametrize("blur_px", [0.6, 1.0])
def test_the_blur_acts_before_the_pixels_integrate_the_image(blur_px):
    """An edge's grey levels are the lens's blurred image integrated over each pixel.

    A face-on chessboard on a pinhole camera puts a square's edge along a pixel column,
    at seven sub-pixel places. Across it, a pixel u sees the step blurred by a Gaussian
    of sigma s and integrated over [u - 1/2, u + 1/2]: the level on the left plus the
    contrast times s (psi((u + 1/2 - e) / s) - psi((u - 1/2 - e) / s)), with e the
    edge and psi(x) = x Phi(x) + phi(x). Blurring the pixels of a sharp render instead
    (the twin's order before) is 12.6 grey levels off at 0.6 px and 3.3 at 1 px; the
    renderer, with 3 x 3 samples per pixel and rounding, 1.2 and 0.9.
    """
    from scipy.stats import norm

    camera = CameraModel(np.array([[800.0, 0.0, 160.0], [0.0, 800.0, 120.0], [0.0, 0.0, 1.0]]),
                         np.zeros(5), (320, 240))
    board = Target("chessboard", (5, 4), 20.0)  # squares of 40 px at 400 mm
    renderer = Renderer(camera, supersample=3)

    def psi(x):
        return x * norm.cdf(x) + norm.pdf(x)

    worst = 0.0
    for shift_px in np.linspace(0.0, 1.0, 7):
        t = np.array([-40.0 + shift_px / 2, -30.0, 400.0])  # 2 px per mm
        image = renderer.render(board, np.eye(3), t, blur_sigma_px=blur_px).astype(float)
        edge = 160 + 2 * t[0]  # the column of board x = 0
        row = image[round(120 + 2 * (10 + t[1]))]  # board y = 10: the middle of a square
        u = np.arange(int(edge) - 4, int(edge) + 6)
        left, right = row[u[0] - 3], row[u[-1] + 3]
        exact = left + (right - left) * blur_px * (psi((u + 0.5 - edge) / blur_px)
                                                   - psi((u - 0.5 - edge) / blur_px))
        worst = max(worst, float(np.abs(row[u] - exact).max()))
    assert worst < 1.5


@pytest.mark.parametrize("kind, grid, flag", [
    # Clustering would find more symmetric grids, but in the reverse (equally valid) order.
    ("circles", (7, 6), cv2.CALIB_CB_SYMMETRIC_GRID),
    # Without clustering, asymmetric grids that span the image's height are often missed.
    ("acircles", (4, 11), cv2.CALIB_CB_ASYMMETRIC_GRID | cv2.CALIB_CB_CLUSTERING),
])
def test_circle_grids_are_found_in_order(camera, renderer, kind, grid, flag):
    """findCirclesGrid finds the dots in our order; blob centres carry a perspective bias.

    The centroid of a dot's image is not the image of its centre (about 0.1 px RMS,
    0.2 to 0.3 px at worst here), hence the loose bound. OpenCV's symmetric grid
    finder gives up on some steep views, so these stay within 30 degrees of tilt.
    """
    target = Target(kind, grid, 20.0)
    params = cv2.SimpleBlobDetector_Params()
    params.maxArea = 1e5  # near views have dots larger than the default 5000 px²
    blobs = cv2.SimpleBlobDetector_create(params)
    errors = []
    for R, t in board_views(camera, target, 6, np.random.default_rng(12), max_tilt_deg=30):
        image = renderer.render(target, R, t, blur_sigma_px=1.0)
        found, centres = cv2.findCirclesGrid(image, target.pattern_size, flags=flag,
                                             blobDetector=blobs)
        assert found
        errors.append(centres.reshape(-1, 2) - truth(camera, target, R, t))
    errors = np.vstack(errors)
    assert np.linalg.norm(errors, axis=1).max() < 1.0
    assert rms(errors) < 0.3


def test_charuco_ids_and_corners_match_ours(camera, renderer):
    """CharucoDetector's corner k is our point k, where the model projects it.

    CharucoDetector sizes its cornerSubPix windows up to the nearest marker corner,
    so marker edges enter them: single corners may be off by slightly more than
    0.1 px, the RMS is well below. A wrong id would be a square (> 20 px) away.
    """
    target = Target("charuco", (10, 7), 20.0, dictionary="DICT_4X4_50", marker_mm=15.0)
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    board = cv2.aruco.CharucoBoard(target.grid, target.spacing_mm, target.marker_mm,
                                   dictionary)
    refinement = cv2.aruco.DetectorParameters()
    refinement.cornerRefinementMinAccuracy = 1e-3  # default 0.1 px: stops too early
    refinement.cornerRefinementMaxIterations = 100
    detector = cv2.aruco.CharucoDetector(board, cv2.aruco.CharucoParameters(), refinement)
    errors = []
    for R, t in board_views(camera, target, 4, np.random.default_rng(13)):
        image = renderer.render(target, R, t, blur_sigma_px=1.0)
        corners, ids, _, _ = detector.detectBoard(image)
        assert ids is not None and len(ids) >= target.point_count // 2
        errors.append(corners.reshape(-1, 2) - truth(camera, target, R, t)[ids.ravel()])
    errors = np.vstack(errors)
    assert np.linalg.norm(errors, axis=1).max() < 0.25
    assert rms(errors) < 0.1


@pytest.mark.parametrize("target", [
    Target("chessboard", (9, 6), 20.0),
    Target("acircles", (4, 11), 15.0),
])
def test_board_views_are_inside_facing_and_cover_the_image(camera, target):
    width, height = camera.image_size
    views = board_views(camera, target, 12, np.random.default_rng(14), max_tilt_deg=40)
    assert len(views) == 12
    again = board_views(camera, target, 12, np.random.default_rng(14), max_tilt_deg=40)
    assert all(np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
               for a, b in zip(views, again, strict=True))
    margin = 0.02 * width
    everything = []
    for R, t in views:
        assert R.shape == (3, 3) and t.shape == (3,)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) > 0
        normal = R[:, 2]  # board z: into the board, away from a camera that sees its face
        assert normal @ t > 0
        points = target.object_points()
        centre = R @ (points.min(axis=0) + points.max(axis=0)) / 2 + t  # bounding box's
        tilt = np.degrees(np.arccos(normal @ centre / np.linalg.norm(centre)))
        assert tilt <= 40.0 + 1e-6
        pixels = truth(camera, target, R, t)
        assert pixels.min() >= margin
        assert pixels[:, 0].max() <= width - 1 - margin
        assert pixels[:, 1].max() <= height - 1 - margin
        assert np.ptp(pixels[:, 0]) <= 0.6 * width + 1
        everything.append(pixels)
    everything = np.vstack(everything)
    for corner in [(0, 0), (width - 1, 0), (0, height - 1), (width - 1, height - 1)]:
        nearest = np.linalg.norm(everything - corner, axis=1).min()
        assert nearest < 0.15 * width  # each image corner is reached, so are the quadrants


def test_noise_has_the_asked_deviation_and_follows_the_seed(camera, renderer):
    target = Target("chessboard", (9, 6), 20.0)
    R, t = board_views(camera, target, 1, np.random.default_rng(15))[0]
    clean = renderer.render(target, R, t).astype(float)
    noisy = renderer.render(target, R, t, noise_std=4.0, rng=np.random.default_rng(3))
    same = renderer.render(target, R, t, noise_std=4.0, rng=np.random.default_rng(3))
    other = renderer.render(target, R, t, noise_std=4.0, rng=np.random.default_rng(4))
    assert np.array_equal(noisy, same)
    assert not np.array_equal(noisy, other)
    # Rounding both images adds 2/12 grey level² of variance.
    assert np.std(noisy - clean) == pytest.approx(np.sqrt(16 + 2 / 12), rel=0.03)
    with pytest.raises(ValueError):
        renderer.render(target, R, t, noise_std=1.0)


def test_rays_reproject_onto_their_samples(camera, renderer):
    s = renderer.supersample
    width, height = camera.image_size
    assert renderer.rays.shape == (2, height * s, width * s)
    rng = np.random.default_rng(16)
    i = np.concatenate([[0, 0, height * s - 1, height * s - 1],
                        rng.integers(0, height * s, 60)])
    j = np.concatenate([[0, width * s - 1, 0, width * s - 1], rng.integers(0, width * s, 60)])
    rays = np.column_stack([renderer.rays[0, i, j], renderer.rays[1, i, j], np.ones(i.size)])
    samples = np.column_stack([(j + 0.5) / s - 0.5, (i + 0.5) / s - 0.5])
    assert np.abs(camera.project(rays) - samples).max() < 1e-6


def test_edges_are_area_sampled():
    """A pixel cut by an edge gets the grey of the area on either side, exactly."""
    k = np.array([[1000.0, 0.0, 32.0], [0.0, 1000.0, 32.0], [0.0, 0.0, 1.0]])
    camera = CameraModel(k, np.zeros(5), (64, 64))
    target = Target("chessboard", (3, 3), 10.0)
    # Facing the camera squarely at 1000 mm: 1 mm is 1 px; corner 0 at pixel (20.3, 20.6).
    image = Renderer(camera, 3).render(target, np.eye(3), [20.3 - 32, 20.6 - 32, 1000.0],
                                       black=0, white=200)
    # Square (1, 1) (x in [20.3, 30.3], y in [20.6, 30.6]) is black; (0, 1) and (1, 0) white.
    row = image[25].astype(float)
    assert row[15] == 200 and row[25] == 0 and row[35] == 200
    assert row[20] == pytest.approx(200 * 0.8, abs=0.5)  # pixel 20 covers [19.5, 20.5]
    assert row[30] == pytest.approx(200 * 0.2, abs=0.5)
    column = image[:, 25].astype(float)
    assert column[20] == 200 and column[30] == 0
    assert column[21] == pytest.approx(200 * 0.1, abs=0.5)  # covers [20.5, 21.5]
    assert column[31] == pytest.approx(200 * 0.9, abs=0.5)


def test_back_of_board_and_missed_rays_see_no_pattern():
    k = np.array([[300.0, 0.0, 79.5], [0.0, 300.0, 59.5], [0.0, 0.0, 1.0]])
    camera = CameraModel(k, [-0.2, 0.1, 0.0, 0.0, 0.0], (160, 120))
    renderer = Renderer(camera, 2)
    target = Target("chessboard", (9, 6), 20.0)
    turned = cv2.Rodrigues(np.array([0.0, np.pi, 0.0]))[0]  # the camera sees the back
    back = renderer.render(target, turned, [90.0, -50.0, 400.0], white=230, background=110)
    assert back.min() >= 110 and back.max() == 230  # blank paper, no print
    behind = renderer.render(target, np.eye(3), [-80.0, -50.0, -300.0], background=110)
    assert np.all(behind == 110)
    # A board lying like a floor below the camera, from behind it to far ahead.
    floor = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    image = renderer.render(target, floor, [-80.0, 10.0, 100.0], black=25, background=110)
    assert np.all(image[:59] == 110)  # above the horizon (row 59.5) and beyond the paper
    assert image[85:].min() == 25  # the print, up to the image's bottom


@pytest.mark.parametrize("kind", ["chessboard", "acircles"])
def test_samples_passed_over_are_those_that_cannot_see_the_paper(camera, renderer, kind,
                                                                 monkeypatch):
    """The rows and columns of samples that the renderer does not shade (they cannot see
    the paper) are exactly those a shading of every sample leaves as background: the
    same image, pixel for pixel, for boards in view, cut by the frame's edge, seen
    edge-on and reaching behind the camera (unblurred: a blur runs on the window near
    what was shaded, `render._blurred_window`)."""
    from core.twin import render

    target = (Target("chessboard", (11, 8), 15.0) if kind == "chessboard" else
              Target.from_spec({"type": "acircles", "grid": [4, 11], "spacing_mm": 15.0,
                                "diameter_mm": 9.0}, "test"))
    poses = [(np.eye(3), [-60.0, -40.0, 700.0]),  # in view
             (cv2.Rodrigues(np.array([0.4, -0.5, 0.2]))[0], [380.0, 150.0, 900.0]),  # cut
             (cv2.Rodrigues(np.array([0.0, 1.52, 0.0]))[0], [0.0, -40.0, 600.0]),  # edge-on
             (np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]]), [-80.0, 60.0, 50.0])]  # floor
    found = [renderer.render(target, R, t) for R, t in poses]
    assert any(np.any(image != 110) for image in found)
    monkeypatch.setattr(render, "_paper_rays", lambda pattern, R, t: None)
    monkeypatch.setattr(render, "_near_paper", lambda qx, qy, paper: slice(0, qx.shape[1]))
    for (R, t), image in zip(poses, found, strict=True):
        assert np.array_equal(renderer.render(target, R, t), image)


def test_a_ray_map_kept_on_disk_is_the_traced_one_and_a_damaged_one_is_traced_again(
        tmp_path, monkeypatch):
    """Where $ROTVIS_RAY_CACHE_DIR is set, a camera's rays are traced once, kept there and
    memory-mapped by every later process, the same to the last bit; a file that does not
    load, or of another size, is traced again and replaced; another camera has its own."""
    import core.twin.render as render

    camera = CameraModel([[300.0, 0, 80.2], [0, 301.0, 59.7], [0, 0, 1]],
                         [-0.1, 0.05, 1e-3, 0.0, 0.0], (160, 120))
    key = (camera.camera_matrix.tobytes(), camera.dist_coeffs.tobytes(), (160, 120), 2)
    traced = render._traced_rays(*key)
    monkeypatch.setenv(render.RAY_CACHE_ENV, str(tmp_path / "rays"))

    def in_a_new_process():
        render._ray_map.cache_clear()  # as a process that has not traced it
        render._row_extents.cache_clear()
        return Renderer(camera, supersample=2).rays

    first = in_a_new_process()
    [kept] = (tmp_path / "rays").glob("rays-*.npy")
    assert np.array_equal(first, traced)
    later = in_a_new_process()
    assert isinstance(later, np.memmap) and np.array_equal(later, traced)
    assert not later.flags.writeable

    kept.write_bytes(kept.read_bytes()[:1000])  # cut short
    assert np.array_equal(in_a_new_process(), traced)
    assert np.array_equal(np.load(kept), traced)  # replaced whole
    np.save(kept, traced[:, :10])  # a map of another size under its name
    assert np.array_equal(in_a_new_process(), traced)

    other = CameraModel(camera.camera_matrix * [[1.01], [1.0], [1.0]], camera.dist_coeffs,
                        (160, 120))
    Renderer(other, supersample=2)
    assert len(list((tmp_path / "rays").glob("rays-*.npy"))) == 2
