"""Images of 10 to 16 bits (uint16, the camera's values scaled to the 16-bit range): saved
losslessly, read at their depth, detected at full depth, replayed and shown."""

from __future__ import annotations

import hashlib

import cv2
import numpy as np
import pytest

from core.detection.depth import (
    MOST_FINDER_GAIN,
    display_copy,
    finder_copy,
    finder_gain,
    grey_levels,
)
from core.detection.images import (
    DEEP_ENTRY,
    Detection,
    DetectionCache,
    detect_file,
    is_deep,
    read_image,
)
from core.detection.points import NotFound, detect_live, detect_target
from core.files import write_png
from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.twin.poses import board_views
from core.twin.render import Renderer

CAMERA = CameraModel(np.array([[900.0, 0, 399.5], [0, 900.0, 299.5], [0, 0, 1]]),
                     np.array([-0.1, 0.05, 0.0, 0.0, 0.0]), (800, 600))
CHESSBOARD = Target("chessboard", (9, 6), 20.0)
CHARUCO = Target("charuco", (8, 6), 30.0, dictionary="DICT_4X4_50", marker_mm=22.0)
# A dim board of low contrast (12 grey levels) under little noise: 8-bit steps are as
# coarse as the noise there, a 12-bit camera's sixteen times finer
DIM = {"black": 8.0, "white": 20.0, "background": 14.0}


@pytest.fixture(scope="module")
def renderer() -> Renderer:
    return Renderer(CAMERA, supersample=2)


def _rms_to_truth(points: np.ndarray, ids: np.ndarray, target: Target, pose) -> float:
    truth = CAMERA.project(target.object_points() @ pose[0].T + pose[1])
    errors = np.linalg.norm(points - truth[ids], axis=1)
    if target.kind == "chessboard":  # the 9x6 board may be numbered from either end
        errors = min(errors, np.linalg.norm(points - truth[::-1][ids], axis=1), key=np.mean)
    return float(np.sqrt(np.mean(errors ** 2)))


def test_write_png_keeps_16_bits_exactly(tmp_path):
    """A uint16 image is a 16-bit PNG that reads back bit for bit, at its depth."""
    rng = np.random.default_rng(0)
    image = rng.integers(0, 65536, (37, 53), dtype=np.uint16)
    image[0, :2] = 0, 65535
    twelve = (rng.integers(0, 4096, (37, 53)) << 4).astype(np.uint16)
    for k, original in enumerate((image, twelve)):
        path = tmp_path / f"deep{k}.png"
        write_png(path, original)
        assert path.read_bytes()[24] == 16  # the IHDR's bit depth
        for back in (read_image(path), cv2.imread(str(path), cv2.IMREAD_UNCHANGED)):
            assert back.dtype == np.uint16 and np.array_equal(back, original)


@pytest.mark.parametrize("ext", ["png", "tiff", "pgm"])
@pytest.mark.parametrize("channels", [1, 3])
def test_16_bit_files_are_told_by_their_header(tmp_path, ext, channels):
    """is_deep says which files `_decode` keeps at 16 bits (their cache entries apart)."""
    grey = np.random.default_rng(4).integers(0, 65536, (20, 30), dtype=np.uint16)
    for image in (grey, (grey >> 8).astype(np.uint8)):
        if ext == "pgm" and channels == 3:
            continue
        path = tmp_path / f"a.{ext}"
        cv2.imwrite(str(path), image if channels == 1 else np.dstack([image] * 3))
        assert is_deep(path.read_bytes()) is (image.dtype == np.uint16)
        assert read_image(path).dtype == image.dtype


def test_eight_bit_files_read_as_before(tmp_path):
    """8-bit files, grey or colour, PNG or JPEG, give what IMREAD_GRAYSCALE gives."""
    rng = np.random.default_rng(1)
    grey = rng.integers(0, 256, (40, 60), dtype=np.uint8)
    colour = rng.integers(0, 256, (40, 60, 3), dtype=np.uint8)
    for name, image in (("g.png", grey), ("c.png", colour), ("g.jpg", grey), ("c.jpg", colour)):
        path = tmp_path / name
        cv2.imwrite(str(path), image)
        back = read_image(path)
        assert back.dtype == np.uint8
        assert np.array_equal(back, cv2.imread(str(path), cv2.IMREAD_GRAYSCALE))
    with pytest.raises(NotFound):
        (tmp_path / "bad.png").write_bytes(b"not an image")
        read_image(tmp_path / "bad.png")


def test_the_three_conversions():
    """Grey levels are 8-bit units at any depth; the display copy is those levels; the
    finders' copy brightens a dim deep image (at most MOST_FINDER_GAIN times); an 8-bit
    image is itself in both copies."""
    eight = np.tile(np.repeat(np.arange(256, dtype=np.uint8), 4), (8, 1))
    assert finder_copy(eight) is eight and display_copy(eight) is eight
    assert np.array_equal(grey_levels(eight), eight.astype(np.float32))
    deep = eight.astype(np.uint16) * 257
    assert np.allclose(grey_levels(deep), eight, atol=1e-4)
    assert np.array_equal(display_copy(deep), eight) and display_copy(deep).dtype == np.uint8
    assert finder_gain(deep) == 1.0 and np.array_equal(finder_copy(deep), eight)
    rng = np.random.default_rng(2)
    dim = (rng.integers(0, 1024, (64, 64)) << 4).astype(np.uint16)  # a quarter of 12 bits
    assert finder_gain(dim) == pytest.approx(4.0, rel=0.01)
    assert finder_copy(dim).max() >= 250  # its steps of grey spread over the 8 bits
    assert finder_gain((dim >> 6).astype(np.uint16)) == MOST_FINDER_GAIN  # a lens cap
    with pytest.raises(TypeError):
        grey_levels(np.zeros((2, 2), np.float32))


def _pair(renderer, target, pose, seed, **light):
    """The same board, light and noise quantised to 8 bits and to 12 (stored << 4)."""
    return tuple(renderer.render(target, *pose, blur_sigma_px=0.8, rng=np.random.default_rng(seed),
                                 bits=bits, **light) for bits in (8, 12))


def test_twelve_bits_find_the_same_board_and_its_corners_at_least_as_well(renderer):
    """On a dim board of low contrast, 8 and 12 bits find the same corners, the 12-bit
    ones closer to the truth (here RMS 0.034 px at 8 bits, 0.025 px at 12; on four
    1280 x 1024 views 0.028 and 0.024 px)."""
    rms = {8: [], 12: []}
    for k, pose in enumerate(board_views(CAMERA, CHESSBOARD, 3, np.random.default_rng(3))):
        images = _pair(renderer, CHESSBOARD, pose, k, noise_std=0.3, **DIM)
        assert images[0].dtype == np.uint8 and images[1].dtype == np.uint16
        # the same light: the 12-bit image in grey levels is the 8-bit one within a step
        assert np.abs(grey_levels(images[1]) - images[0]).max() <= 0.55
        found = [detect_target(image, CHESSBOARD) for image in images]
        assert np.array_equal(found[0].ids, found[1].ids)
        assert np.abs(found[0].points_px - found[1].points_px).max() < 0.3
        for bits, result in zip((8, 12), found, strict=True):
            rms[bits].append(_rms_to_truth(result.points_px, result.ids, CHESSBOARD, pose))
        # the live view's quick search misses the board in the 8-bit image, whose 12
        # grey levels of contrast its quick test does not see; the 12-bit image's
        # finders' copy is brightened 12 times
        with pytest.raises(NotFound):
            detect_live(images[0], CHESSBOARD)
        assert finder_gain(images[1]) > 10
        live, _ = detect_live(images[1], CHESSBOARD)
        assert np.abs(live - found[1].points_px).max() < 2.0
    eight, twelve = (float(np.sqrt(np.mean(np.square(rms[b])))) for b in (8, 12))
    assert twelve <= eight, (eight, twelve)


@pytest.mark.parametrize("kind", ["charuco", "circles"])
def test_other_targets_at_twelve_bits(renderer, kind):
    """ChArUco (ArUco's markers on the finders' copy) and circle grids (the dots'
    centroids at full depth) give at 12 bits the points they give at 8."""
    target = CHARUCO if kind == "charuco" else Target("circles", (7, 6), 20.0)
    pose = board_views(CAMERA, target, 1, np.random.default_rng(5), max_tilt_deg=30)[0]
    images = _pair(renderer, target, pose, 6, noise_std=1.0)
    found = [detect_target(image, target) for image in images]
    assert np.array_equal(found[0].ids, found[1].ids)
    assert np.abs(found[0].points_px - found[1].points_px).max() < 0.1
    rms = [_rms_to_truth(f.points_px, f.ids, target, pose) for f in found]
    assert rms[1] <= rms[0] + 0.005, rms


def test_an_underexposed_twelve_bit_frame_is_searched_brightened(renderer):
    """A frame whose paper reaches 16 grey levels (a sixteenth of the range): the
    finders search a copy brightened 16 times, the corners are measured at full depth."""
    pose = board_views(CAMERA, CHESSBOARD, 1, np.random.default_rng(7))[0]
    image = _pair(renderer, CHESSBOARD, pose, 8, noise_std=0.1,
                  black=2.0, white=14.0, background=8.0)[1]
    assert finder_gain(image) > 10
    found = detect_target(image, CHESSBOARD)
    assert _rms_to_truth(found.points_px, found.ids, CHESSBOARD, pose) < 0.05


def test_a_16_bit_png_detects_as_the_array_did(renderer, tmp_path):
    """write_png, then detect_file (read at full depth) gives the in-memory array's
    corners exactly, detected and from the cache, whose entry for a 16-bit file is
    apart from those of the 8-bit detection earlier rotvis made of it (an entry under
    that name is not taken)."""
    pose = board_views(CAMERA, CHESSBOARD, 1, np.random.default_rng(9))[0]
    image = _pair(renderer, CHESSBOARD, pose, 10, noise_std=0.3, **DIM)[1]
    expected = detect_target(image, CHESSBOARD)
    path = tmp_path / "deep.png"
    write_png(path, image)
    cache = tmp_path / "cache"
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    assert is_deep(path.read_bytes())
    stale = Detection("deep.png", False, "detected in 8 bits", (800, 600))
    DetectionCache(cache).put(digest, CHESSBOARD, stale)  # as rotvis 8-bit detection put it
    for cached in (False, True):
        result = detect_file(path, CHESSBOARD, str(cache))
        assert result.found and result.cached is cached and result.image_size == (800, 600)
        assert np.array_equal(result.points_px, expected.points_px)
        assert np.array_equal(result.ids, expected.ids)
        assert np.array_equal(result.sigma_scale, expected.sigma_scale)
    names = sorted(p.name for p in cache.iterdir())
    assert len(names) == 2 and sum(DEEP_ENTRY in name for name in names) == 1
    cv2.imwrite(str(tmp_path / "eight.png"), display_copy(image))
    assert not is_deep((tmp_path / "eight.png").read_bytes())
    detect_file(tmp_path / "eight.png", CHESSBOARD, str(cache))
    assert sum(DEEP_ENTRY in p.name for p in cache.iterdir()) == 1


def test_a_16_bit_set_calibrates_as_its_8_bit_self(rendered, shared_detections, tmp_path):
    """The simulated intrinsics set with its PNGs made 16-bit (each value << 8, as a
    camera of 8 significant bits gives them in 16) calibrates by `rotvis batch` to the
    8-bit set's intrinsics within their sigma."""
    import yaml

    from app.cli.main import main
    from tests.conftest import copied

    results = {}
    for bits in (8, 16):
        folder = copied(rendered("intrinsics", 3), tmp_path / str(bits))
        if bits == 16:
            for png in folder.rglob("*.png"):
                grey = cv2.imread(str(png), cv2.IMREAD_GRAYSCALE)
                write_png(png, grey.astype(np.uint16) << 8)
        out = folder / "calibration.yaml"
        assert main(["batch", str(folder), "-o", str(out), "-q"]) == 0
        results[bits] = yaml.safe_load(out.read_text())["cameras"]["main"]
    eight, deep = results[8], results[16]
    assert deep["views_used"] == eight["views_used"] == 15
    k8, k16 = np.array(eight["camera_matrix"]), np.array(deep["camera_matrix"])
    differences = [k16[0, 0] - k8[0, 0], k16[1, 1] - k8[1, 1], k16[0, 2] - k8[0, 2],
                   k16[1, 2] - k8[1, 2]]
    for difference, sigma in zip(differences, eight["focal_std_px"]
                                 + eight["principal_point_std_px"], strict=True):
        assert abs(difference) < sigma
    assert abs(deep["rms_px"] - eight["rms_px"]) < 0.01


def _deep_set(renderer, folder, count: int) -> list[np.ndarray]:
    """An image set in `folder` of `count` 12-bit views of camera "cam" (16-bit PNGs)."""
    from core.formats.imageset import CameraEntry, Frame, ImageSet

    (folder / "img").mkdir(parents=True)
    imageset = ImageSet(folder, {"board": CHESSBOARD}, {"cam": CameraEntry()})
    saved = []
    for k, pose in enumerate(board_views(CAMERA, CHESSBOARD, count, np.random.default_rng(11))):
        image = _pair(renderer, CHESSBOARD, pose, k, noise_std=0.5)[1]
        write_png(folder / f"img/{k}.png", image)
        imageset.frames.append(Frame(f"img/{k}.png", "cam", "board", "intrinsics", shot=k))
        saved.append(image)
    imageset.save()
    return saved


def test_an_acquisition_saves_16_bit_frames_as_grabbed(renderer, tmp_path):
    """A sequence run with a 16-bit camera (a replay of a 16-bit set) writes each frame
    as the camera gave it, 16 bits losslessly."""
    import yaml

    from core.acquisition.sequences import acquire, load_sequence
    from core.formats.imageset import load_imageset
    from core.jobs import run_job
    from devices.cameras.replay import ReplayCamera
    from devices.controllers.sim import sim_turntable

    saved = _deep_set(renderer, tmp_path / "source", 2)
    sequence = tmp_path / "sequence.yaml"
    sequence.write_text(yaml.safe_dump({
        "rotvis_sequence": 1, "settle_s": 0.0,
        "turntable": {"driver": "sim", "axes": {"pan": "pan"}},
        "targets": {"board": {"type": "chessboard", "grid": [9, 6], "spacing_mm": 20}},
        "cameras": {"cam": {"backend": "replay", "target": "board"}},
        "shots": [{"role": "offset", "target": "board", "cameras": ["cam"],
                   "pan_deg": {"from": 0, "to": 1, "step": 1}}]}))
    run_job(acquire(load_sequence(sequence), tmp_path / "set", sim_turntable(),
                    {"cam": ReplayCamera(str(tmp_path / "source"), "cam")}))
    written = load_imageset(tmp_path / "set")
    assert len(written.frames) == 2
    for frame, image in zip(written.frames, saved, strict=True):
        back = read_image(written.path_of(frame.image))
        assert back.dtype == np.uint16 and np.array_equal(back, image)


def test_a_replay_of_a_16_bit_set_in_the_live_view(renderer, tmp_path, qtbot):
    """A replay camera over a 16-bit set gives its frames as saved; the live feed detects
    on them, the live view draws their 8-bit display copy and keeps the frame as it is."""
    from app.gui.live_view import LiveView
    from devices.cameras.replay import ReplayCamera

    saved = _deep_set(renderer, tmp_path, 2)
    camera = ReplayCamera(str(tmp_path), "cam")
    assert camera.image_size() == (800, 600)
    grab = camera.grab()
    assert grab.image.dtype == np.uint16 and np.array_equal(grab.image, saved[0])

    view = LiveView()
    qtbot.addWidget(view)
    drawn = []
    view.drawn.connect(drawn.append)
    failures = []
    view.start(ReplayCamera(str(tmp_path), "cam"), CHESSBOARD, failures.append)
    try:
        qtbot.waitUntil(lambda: len(drawn) >= 1 and view.frame is not None, timeout=30000)
    finally:
        view.stop()
    assert drawn[0] is not None and len(drawn[0]) == CHESSBOARD.point_count
    assert view.frame.dtype == np.uint16
    assert any(np.array_equal(view.frame, image) for image in saved)
    shown = view.image.image
    assert shown.dtype == np.uint8 and np.array_equal(shown, display_copy(view.frame))


def test_the_intrinsics_wizard_takes_a_16_bit_view_at_its_depth(window, qtbot, monkeypatch,
                                                                  tmp_path):
    """The live intrinsics capture with a 16-bit camera (a replay of a 16-bit set of the
    wizard's board) saves the view as the camera gave it: a 16-bit PNG, bit for bit."""
    from core.formats.imageset import CameraEntry, Frame, ImageSet
    from devices.cameras.replay import ReplayCamera

    wizard = window.open_intrinsics()
    target = wizard.page(0).target()
    model = window.devices.rig.cameras["main"].model
    folder = tmp_path / "deep"
    (folder / "img").mkdir(parents=True)
    imageset = ImageSet(folder, {"board": target}, {"main": CameraEntry()})
    renderer = Renderer(model, supersample=2)
    saved = []
    for k, pose in enumerate(board_views(model, target, 2, np.random.default_rng(13))):
        saved.append(renderer.render(target, *pose, blur_sigma_px=0.8, noise_std=0.5,
                                     rng=np.random.default_rng(k), bits=12))
        write_png(folder / f"img/{k}.png", saved[-1])
        imageset.frames.append(Frame(f"img/{k}.png", "main", "board", "intrinsics", shot=k))
    imageset.save()
    monkeypatch.setattr(window.devices, "camera",
                        lambda *args, **kwargs: ReplayCamera(str(folder), "main"))
    wizard.next()
    live = wizard.page(1)
    # the replay's two frames drawn, then it has no more: the last one stays on screen
    qtbot.waitUntil(lambda: "no more images" in live.status.text(), timeout=60000)
    assert live._points is not None and live.view.frame.dtype == np.uint16
    live.automatic.setChecked(False)
    before = len(live.imageset.frames) if live.imageset is not None else 0
    live.capture()
    live.writer.waitForDone()
    assert len(live.imageset.frames) == before + 1
    written = read_image(live.imageset.path_of(live.imageset.frames[-1].image))
    assert written.dtype == np.uint16 and np.array_equal(written, saved[-1])


def test_the_image_views_show_a_16_bit_file(qtbot, tmp_path):
    """The wizards' image views read a 16-bit file at its depth and show its display
    copy: the picture's grey is the file's grey levels."""
    from app.gui.qt import QtGui, QtWidgets
    from app.gui.widgets import CameraViews

    image = np.full((60, 80), 200 * 257, np.uint16)
    image[:, 40:] = 50 * 257
    write_png(tmp_path / "deep.png", image)
    holder = QtWidgets.QWidget()
    qtbot.addWidget(holder)
    views = CameraViews(["cam"])
    holder.setLayout(views)
    views.show_image("cam", tmp_path / "deep.png")
    picture = views.pictures["cam"].pixmap().toImage().convertToFormat(
        QtGui.QImage.Format_Grayscale8)
    assert picture.width() > 0
    left, right = (QtGui.qGray(picture.pixel(x, picture.height() // 2))
                   for x in (5, picture.width() - 5))
    assert abs(left - 200) <= 1 and abs(right - 50) <= 1
    views.show_image("cam", tmp_path / "missing.png")
    assert views.pictures["cam"].text() == "no image"


def test_the_intrinsics_preview_of_a_16_bit_view(renderer, qtbot, tmp_path):
    """The intrinsics results' preview reads a 16-bit view at its depth, undistorts it
    there and draws its display copy."""
    from app.gui.qt import QtCore, QtWidgets
    from app.gui.wizards.intrinsics import ResultsPage
    from core.formats.imageset import load_imageset

    saved = _deep_set(renderer, tmp_path, 1)[0]
    page = ResultsPage(tmp_path, QtCore.QThreadPool())
    qtbot.addWidget(page)
    page.imageset, page.camera = load_imageset(tmp_path), CAMERA
    item = QtWidgets.QListWidgetItem("0")
    item.setData(QtCore.Qt.UserRole, "img/0.png")
    page.views.addItem(item)
    page.undistorted.setChecked(False)
    page.views.setCurrentRow(0)  # drawn as taken
    assert np.array_equal(page.preview_image.image, display_copy(saved))
    page.undistorted.setChecked(True)  # drawn again, undistorted
    shown = page.preview_image.image
    assert shown.dtype == np.uint8
    assert np.array_equal(shown, display_copy(CAMERA.undistort_image(saved)))


def test_a_12_bit_pylon_camera_in_the_live_view(tmp_path, qtbot):
    """pylon's emulator as a Mono12 camera (where the pylon backend is there: main's),
    shown a dim 12-bit board: its grabs are the 16-bit image as served, the live feed
    finds the board on them and the view draws their display copy."""
    pytest.importorskip("pypylon", reason="the basler extra (pypylon) is not installed")
    pylon = pytest.importorskip("devices.cameras.pylon", reason="no pylon backend here")
    from app.gui.live_view import LiveView
    from core.twin.rig import default_rig

    rig = default_rig()
    model, board = rig.cameras["main"].model, rig.targets["ref"].target
    t = np.array([-board.object_points()[:, 0].mean(), -board.object_points()[:, 1].mean(),
                  600.0])
    image = Renderer(model).render(board, np.eye(3), t, blur_sigma_px=0.6, noise_std=0.3,
                                   rng=np.random.default_rng(1), bits=12, black=4.0,
                                   white=16.0, background=10.0)
    write_png(tmp_path / "served.png", image)
    camera = pylon.PylonCamera(serial="0815-0000", pixel_format="Mono12",
                               roi=(0, 0, *model.image_size))
    view = LiveView()
    qtbot.addWidget(view)
    drawn = []
    view.drawn.connect(drawn.append)
    try:
        camera.serve_image_file(tmp_path / "served.png")
        grab = camera.grab()
        assert grab.image.dtype == np.uint16 and np.array_equal(grab.image, image)
        view.start(camera, board, lambda sentence: None)
        qtbot.waitUntil(lambda: any(points is not None for points in drawn), timeout=30000)
        view.stop()
    finally:
        view.stop()
        camera.close()
    assert view.frame.dtype == np.uint16 and np.array_equal(view.frame, image)
    assert np.array_equal(view.image.image, display_copy(image))
