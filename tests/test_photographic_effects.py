"""The twin's photographic effects (`core.twin.photographic`): each does what it says on a
render, all are off by default, `rotvis simulate` takes them, and rotvis's corners hold
beside plain OpenCV's on a set that has them all."""

from __future__ import annotations

import io
from dataclasses import replace

import numpy as np
import pytest
import yaml
from PIL import Image

from app.cli.main import main
from benchmarks.photographic_effects import PIPELINES, pipeline_errors, summary
from core.formats.imageset import load_imageset
from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.twin.photographic import Effects, encode_jpeg, glare_points
from core.twin.poses import board_views
from core.twin.render import Renderer
from core.twin.rig import default_rig
from core.twin.scenarios import CALIBRATION_BOARD, SimulationOptions, adjusted_rig

# A pinhole camera looking at a face-on chessboard 400 mm away: 2 px a mm, squares of 40 px,
# the board's x = 0 at column 160 + 2 t_x.
PINHOLE = CameraModel(np.array([[800.0, 0.0, 160.0], [0.0, 800.0, 120.0], [0.0, 0.0, 1.0]]),
                      np.zeros(5), (320, 240))
BOARD = Target("chessboard", (5, 4), 20.0)
FACE_ON = (np.eye(3), np.array([-40.3, -30.2, 400.0]))
# the IJG's luminance quantization table (JPEG standard, Annex K), row by row
IJG_LUMINANCE = np.array([
    16, 11, 10, 16, 24, 40, 51, 61, 12, 12, 14, 19, 26, 58, 60, 55,
    14, 13, 16, 24, 40, 57, 69, 56, 14, 17, 22, 29, 51, 87, 80, 62,
    18, 22, 37, 56, 68, 109, 103, 77, 24, 35, 55, 64, 81, 104, 113, 92,
    49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99])


@pytest.fixture(scope="module")
def pinhole() -> Renderer:
    return Renderer(PINHOLE, supersample=3)


def ijg_table(quality: int) -> np.ndarray:
    """The luminance table libjpeg writes at `quality` (jpeg_quality_scaling)."""
    scale = 5000 // quality if quality < 50 else 200 - 2 * quality
    return np.clip((IJG_LUMINANCE * scale + 50) // 100, 1, 255)


def test_effects_off_render_as_without_them(pinhole):
    """Every effect at zero strength, whatever its other settings, leaves the render as it
    is without effects, to the bit (the default of every existing render)."""
    plain = pinhole.render(BOARD, *FACE_ON, blur_sigma_px=0.6, noise_std=1.5,
                           rng=np.random.default_rng(3))
    idle = Effects(motion_deg=45.0, glare_px=30.0, glare_peak=100.0, roughness_scale_mm=2.0,
                   print_seed=9)
    again = pinhole.render(BOARD, *FACE_ON, blur_sigma_px=0.6, noise_std=1.5,
                           rng=np.random.default_rng(3), effects=idle)
    assert idle.on == {}
    np.testing.assert_array_equal(plain, again)
    moved = pinhole.render(BOARD, *FACE_ON, blur_sigma_px=0.6, noise_std=1.5,
                           rng=np.random.default_rng(3), effects=Effects(defocus_px=1.0))
    assert np.abs(moved.astype(int) - plain).max() > 10  # and an effect that is on shows


@pytest.mark.parametrize("quality, most_rms, most_error", [(75, 2.5, 24), (95, 1.6, 8)])
def test_jpeg_is_jpeg_at_that_quality_close_to_the_lossless_image(pinhole, quality, most_rms,
                                                                  most_error):
    """The file is a baseline greyscale JPEG whose quantization table is libjpeg's at that
    quality, and decodes to the lossless render give or take the compression's error
    (measured over three seeds of 1.5 grey levels of noise: RMS 2.01 and 1.27 grey levels,
    at most 16 to 19 and 6, at 75 and 95; 1.67 and 9 to 12 at 85)."""
    image = pinhole.render(BOARD, *FACE_ON, blur_sigma_px=0.6, noise_std=1.5,
                           rng=np.random.default_rng(4))
    data = encode_jpeg(image, quality)
    assert data[:2] == b"\xff\xd8"
    with Image.open(io.BytesIO(data)) as decoded:
        assert decoded.format == "JPEG" and decoded.mode == "L"
        np.testing.assert_array_equal(np.array(decoded.quantization[0]), ijg_table(quality))
        error = np.array(decoded, float) - image
    rms = float(np.sqrt(np.mean(error**2)))
    assert 0 < rms < most_rms and np.abs(error).max() <= most_error


def test_defocus_spreads_an_edge_as_a_pillbox_of_that_radius(pinhole):
    """Across a square's edge at column e, a pixel u sees the step spread by a disc of
    radius R and integrated over [u - 1/2, u + 1/2]: the disc's share beyond x is
    F(x) = 1/2 - (x sqrt(R^2 - x^2) + R^2 asin(x / R)) / (pi R^2). Its steepest slope is
    the contrast times 2 / (pi R), 0.21 of it at R = 3 px where the sharp edge has all of it.
    """
    radius = 3.0
    for shift_px in (0.0, 0.35, 0.7):
        R, t = np.eye(3), np.array([-40.0 + shift_px / 2, -30.0, 400.0])
        image = pinhole.render(BOARD, R, t, effects=Effects(defocus_px=radius)).astype(float)
        edge = 160 + 2 * t[0]
        row = image[round(120 + 2 * (10 + t[1]))]  # board y = 10: the middle of a square
        u = np.arange(int(edge) - 5, int(edge) + 7)
        left, right = row[u[0] - 4], row[u[-1] + 4]
        x = np.linspace(-0.5, 0.5, 201)[None, :] + (u - edge)[:, None]
        c = np.clip(x, -radius, radius)
        beyond = 0.5 + (c * np.sqrt(radius**2 - c**2) + radius**2 * np.arcsin(c / radius)) / (
            np.pi * radius**2)
        exact = left + (right - left) * beyond.mean(axis=1)
        assert np.abs(row[u] - exact).max() < 1.0
        assert np.abs(np.diff(row)).max() == pytest.approx(
            abs(right - left) * 2 / (np.pi * radius), rel=0.06)


def test_glare_raises_the_pixels_to_its_peak_within_its_size(pinhole):
    """Within a highlight's core every pixel is at least its peak, the board's light plus
    the peak (clipped at 255); beyond its halo nothing changed."""
    effects = Effects(glare_count=2, glare_px=6.0, glare_peak=180.0)
    plain = pinhole.render(BOARD, *FACE_ON, blur_sigma_px=0.6).astype(int)
    glare = pinhole.render(BOARD, *FACE_ON, blur_sigma_px=0.6, rng=np.random.default_rng(5),
                           effects=effects).astype(int)
    R, t = FACE_ON
    centres = PINHOLE.project(glare_points(np.random.default_rng(5), 2, BOARD.object_points())
                              @ R.T + t)
    v, u = np.mgrid[:240, :320]
    distance = np.min([np.hypot(u - cu, v - cv) for cu, cv in centres], axis=0)
    core = distance <= effects.glare_px - 1.5
    assert core.sum() > 120  # two cores of 4.5 px radius: 127 pixels
    assert glare[core].min() >= effects.glare_peak
    np.testing.assert_allclose(glare[core], np.minimum(plain[core] + 180, 255), atol=1)
    far = distance > effects.glare_px * 3 + 3
    np.testing.assert_array_equal(glare[far], plain[far])


@pytest.mark.parametrize("length_px, angle_deg", [(6.0, 0.0), (7.0, -30.0)])
def test_motion_blur_is_the_image_moving_along_its_direction(pinhole, length_px, angle_deg):
    """The blurred render is the mean of the sharp renders shifted evenly from -L/2 to +L/2
    along the direction (the board at mid-exposure is the truth): on a face-on board under a
    pinhole, shifting the board by d Z / f mm shifts its image by d px. Measured: RMS 0.20
    to 0.30 grey levels apart, at most 1.6 (both rounded to whole levels). Within L/2 of
    the image's border the blur sees the image mirrored beyond it, as the optical blur does.
    """
    R, t = FACE_ON
    blurred = pinhole.render(BOARD, R, t, blur_sigma_px=0.6, effects=Effects(
        motion_px=length_px, motion_deg=angle_deg)).astype(float)
    direction = np.array([np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg)), 0.0])
    shifts = np.linspace(-length_px / 2, length_px / 2, 61)
    mean = np.mean([pinhole.render(BOARD, R, t + direction * s * 400.0 / 800.0,
                                   blur_sigma_px=0.6).astype(float) for s in shifts], axis=0)
    inside = int(np.ceil(length_px / 2)) + 2
    apart = (blurred - mean)[inside:-inside, inside:-inside]
    assert np.abs(apart).max() < 2.0 and np.sqrt(np.mean(apart**2)) < 0.4
    sharp = pinhole.render(BOARD, R, t, blur_sigma_px=0.6).astype(float)
    assert np.abs(blurred - sharp).max() > 40  # and the smear is there


def _edge_offsets_px(image: np.ndarray, edges: np.ndarray, spans: np.ndarray,
                     half: int) -> np.ndarray:
    """Where each vertical edge (nominal columns `edges`, px) crosses each row of `spans`
    (rows between corners), less its nominal column: from the profile across it over
    +-`half` px, as the share of the pixels on the far side's level."""
    out = []
    for edge in edges:
        u0 = int(round(edge)) - half
        for v in spans:
            profile = image[v, u0:u0 + 2 * half + 1].astype(float)
            near, far = profile[:3].mean(), profile[-3:].mean()
            share = (profile - far) / (near - far)
            out.append(u0 - 0.5 + share.sum() - edge)
    return np.array(out)


def test_roughness_moves_the_edges_by_its_amplitude_with_zero_mean():
    """Edges of a rough print are off by the field: RMS the set amplitude, mean zero (over
    140 mm of edges, about 280 correlation lengths: 6 % of the amplitude at one sigma);
    the same print (seed) in another place is the same image moved with the board."""
    camera = CameraModel(np.array([[2000.0, 0.0, 320.0], [0.0, 2000.0, 240.0], [0, 0, 1]]),
                         np.zeros(5), (640, 480))  # 100 mm away: 20 px a mm
    board = Target("chessboard", (12, 9), 2.0)
    renderer = Renderer(camera, supersample=3)
    amplitude_mm = 0.05
    effects = Effects(roughness_mm=amplitude_mm, roughness_scale_mm=0.5, print_seed=7)
    t = np.array([-11.0, -8.0, 100.0])  # the board's x = 0 at column 100, y = 0 at row 80
    rough = renderer.render(board, np.eye(3), t, effects=effects)
    edges = 100 + 40 * np.arange(12)
    rows = np.concatenate([80 + 40 * k + np.arange(-30, -9) for k in range(1, 10)])
    offsets = _edge_offsets_px(rough, edges, rows, 12) / 20  # mm
    sharp = _edge_offsets_px(renderer.render(board, np.eye(3), t), edges, rows, 12) / 20
    assert np.abs(sharp).max() < 0.002  # the measure itself
    assert abs(offsets.mean()) < 0.2 * amplitude_mm
    assert np.sqrt(np.mean(offsets**2)) == pytest.approx(amplitude_mm, rel=0.2)
    moved = renderer.render(board, np.eye(3), t + [0.5, 0.0, 0.0], effects=effects)
    assert np.abs(moved[:, 10:].astype(int) - rough[:, :-10]).max() <= 1  # 10 px: 0.5 mm
    other = renderer.render(board, np.eye(3), t, effects=Effects(
        roughness_mm=amplitude_mm, roughness_scale_mm=0.5, print_seed=8))
    assert np.abs(other.astype(int) - rough).max() > 20


def test_simulate_writes_the_effects_asked(tmp_path):
    """`rotvis simulate` with every effect: JPEG files at the quality asked, the effects in
    the set's record; a bad value is one line, exit 2."""
    out = tmp_path / "set"
    assert main(["simulate", "intrinsics", "-o", str(out), "--image-size", "320x256",
                 "--workers", "1", "-q", "--jpeg", "80", "--defocus", "1", "--motion-blur", "2",
                 "--motion-direction", "45", "--glare", "1", "--glare-size", "5",
                 "--glare-peak", "150", "--roughness", "0.05"]) == 0
    imageset = load_imageset(out)
    assert imageset.frames and all(f.image.endswith(".jpg") for f in imageset.frames)
    with Image.open(imageset.path_of(imageset.frames[0].image)) as image:
        assert image.format == "JPEG" and image.size == (320, 256)
        np.testing.assert_array_equal(np.array(image.quantization[0]), ijg_table(80))
    record = yaml.safe_load((out / "imageset.yaml").read_text())["simulated"]
    assert record == {"scenario": "intrinsics", "seed": 0, "effects": {
        "defocus_px": 1.0, "motion_px": 2.0, "motion_deg": 45.0, "glare_count": 1,
        "glare_px": 5.0, "glare_peak": 150.0, "roughness_mm": 0.05, "roughness_scale_mm": 0.5,
        "jpeg_quality": 80}}


@pytest.mark.parametrize("option, value", [("--jpeg", "0"), ("--jpeg", "80.5"),
                                           ("--defocus", "-1"), ("--glare-peak", "300"),
                                           ("--roughness", "nan"), ("--glare-size", "0")])
def test_bad_effects_are_one_line(tmp_path, capsys, option, value):
    with pytest.raises(SystemExit) as exit_info:
        main(["simulate", "intrinsics", "-o", str(tmp_path / "set"), option, value])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert option in err and len(err.splitlines()) == 1
    assert not (tmp_path / "set").exists()


MODERATE = Effects(defocus_px=1.0, motion_px=2.0, motion_deg=30.0, roughness_mm=0.03,
                   print_seed=1)


@pytest.mark.parametrize("effects", [
    pytest.param(MODERATE, id="defocus-motion-roughness"),
    pytest.param(replace(MODERATE, glare_count=1, glare_px=8.0, glare_peak=200.0),
                 id="and-glare"),
])
def test_rotvis_holds_beside_opencv_on_a_moderately_degraded_set(tmp_path, effects):
    """On 8 views of the twin's intrinsics board by its main camera at 640 x 512, written as
    JPEG 85, with defocus 1 px, motion 2 px and a print rough by 0.03 mm (and a highlight
    of 8 px at 200), rotvis keeps at least as many views as the best of plain OpenCV's
    pipelines, and the corners it trusts (the benchmark's `pipeline_errors`) are no
    further from the truth (RMS and 95th percentile) than any of theirs. Measured without
    the highlight: all keep 8; RMS / 95th percentile 0.038 / 0.067 px rotvis, 0.073 /
    0.129 cornerSubPix, 0.117 / 0.213 SB, 0.090 / 0.152 SB accuracy. With it: rotvis 6
    views, SB 5, cornerSubPix 3; rotvis 0.042 / 0.070 px over the corners it trusts
    (0.382 px RMS over all of them: the 12 it flags, sigma scales 11 to 180, are up to
    6.9 px off), the best of OpenCV's 0.313 px RMS."""
    camera = adjusted_rig(default_rig(), SimulationOptions(image_size=(640, 512))).cameras[
        "main"].model
    renderer = Renderer(camera, supersample=3)
    errors = {p: [] for p in PIPELINES}
    for k, (R, t) in enumerate(board_views(camera, CALIBRATION_BOARD, 8,
                                           np.random.default_rng(0))):
        image = renderer.render(CALIBRATION_BOARD, R, t, blur_sigma_px=0.6, noise_std=1.5,
                                rng=np.random.default_rng([0, k]), effects=effects)
        path = tmp_path / f"view{k}.jpg"
        path.write_bytes(encode_jpeg(image, 85))
        truth_px = camera.project(CALIBRATION_BOARD.object_points() @ R.T + t)
        for pipeline, e in pipeline_errors(path, CALIBRATION_BOARD, truth_px).items():
            errors[pipeline].append(e)
    kept, rms, p95 = summary(errors["rotvis"])
    theirs = [summary(errors[p]) for p in PIPELINES[1:]]
    assert kept >= max(k for k, _, _ in theirs)
    assert rms <= min(r for _, r, _ in theirs) and p95 <= min(p for _, _, p in theirs)


def test_the_sigma_under_glare_is_honest_over_seeded_sets(tmp_path, capsys):
    """The corners the glare spoils are weighed by their sigma scale: over 10 seeded
    intrinsics sets at 640 x 512 with 2 highlights of 5 px at 200 in every image, the
    intrinsics' errors from the truth over the sigma rotvis prints have an RMS within a
    factor of two of 1 (measured: 1.07, the clean sets 1.24), and the highlights did
    spoil corners (the step says how many it left out of its fit)."""
    ratios, spoiled = [], 0
    for seed in range(10):
        folder, out = tmp_path / f"set{seed}", tmp_path / f"calibration{seed}.yaml"
        # rendered in this process: the ten sets' one camera builds its ray map once
        # (a pool's fresh processes would build it again for every set)
        assert main(["simulate", "intrinsics", "-o", str(folder), "--seed", str(seed),
                     "--image-size", "640x512", "--glare", "2", "--glare-size", "5",
                     "--glare-peak", "200", "--workers", "1", "-q"]) == 0
        assert main(["intrinsics", str(folder / "imageset.yaml"), "-o", str(out), "-q",
                     "--no-cache"]) == 0
        spoiled += "found less well than their view's others" in capsys.readouterr().err
        camera = yaml.safe_load(out.read_text())["cameras"]["main"]
        true = yaml.safe_load((folder / "truth.yaml").read_text())["cameras"]["main"]
        k, k_true = np.array(camera["camera_matrix"]), np.array(true["camera_matrix"])
        error = [k[0, 0] - k_true[0, 0], k[1, 1] - k_true[1, 1], k[0, 2] - k_true[0, 2],
                 k[1, 2] - k_true[1, 2]]
        ratios.append(np.array(error) / (camera["focal_std_px"]
                                         + camera["principal_point_std_px"]))
    assert spoiled >= 5
    assert 0.5 <= np.sqrt(np.mean(np.square(ratios))) <= 2.0
