"""Nothing a user has is lost through the command line: files put into a simulated set,
a calibration file given as the output by mistake or rewritten by `rotvis moved` and by a
merge (every key rotvis wrote survives), and results that a damaged detection cache
would have spoilt."""

from __future__ import annotations

import contextlib
import errno
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

# a simulated set of a few seconds: 15 images of 320 x 256 px render in 2.8 s on the loaded
# machine, where the offset scenario's shortest sweep (3 frames and its 13 of the check)
# took 28 s
QUICK_SET = ["intrinsics", "--image-size", "320x256", "-q"]


def rotvis(*args, env: dict | None = None) -> subprocess.CompletedProcess:
    """`rotvis ARGS` as a user runs it, in a subprocess."""
    return subprocess.run([sys.executable, "-m", "app", *map(str, args)], capture_output=True,
                          text=True, timeout=600, env={**os.environ, **(env or {})})


def one_error_line(result: subprocess.CompletedProcess, status: int) -> str:
    """The one line of a refused command (exit `status`, no traceback)."""
    lines = result.stderr.strip().splitlines()
    assert result.returncode == status, result.stderr
    assert len(lines) == 1 and lines[0].startswith("rotvis: error: "), result.stderr
    return lines[0]


def state(path: Path) -> tuple[bytes, int]:
    """A file's bytes and modification time: what 'untouched' means."""
    return path.read_bytes(), path.stat().st_mtime_ns


def png_bytes() -> bytes:
    import cv2

    return cv2.imencode(".png", np.full((40, 60), 90, np.uint8))[1].tobytes()


# --- a simulated set replaced only as far as its own files go ---------------------------

def test_simulate_over_a_set_keeps_the_files_put_among_its_images(tmp_path):
    folder = tmp_path / "set"
    assert rotvis("simulate", *QUICK_SET, "--seed", "1", "-o", folder).returncode == 0
    mine = {folder / "img" / "my_photo.png": png_bytes(),
            folder / "img" / "notes" / "lens.txt": b"the 16 mm lens\n",
            folder / "calibration.yaml": b"kept as before\n"}
    for path, data in mine.items():
        path.parent.mkdir(exist_ok=True)
        path.write_bytes(data)
    result = rotvis("simulate", *QUICK_SET, "--seed", "2", "-o", folder)
    assert result.returncode == 0, result.stderr
    assert {path: path.read_bytes() for path in mine} == mine
    manifest = yaml.safe_load((folder / "imageset.yaml").read_text())
    assert manifest["simulated"]["seed"] == 2
    assert all((folder / f["image"]).is_file() for f in manifest["frames"])


def test_simulate_into_an_empty_folder_that_exists(tmp_path):
    """As the application's simulated rig does, into the folder a project made for it."""
    folder = tmp_path / "set"
    folder.mkdir()
    result = rotvis("simulate", *QUICK_SET, "-o", folder)
    assert result.returncode == 0, result.stderr
    assert (folder / "imageset.yaml").is_file()


def test_simulate_refuses_to_write_over_a_file_its_set_does_not_name(tmp_path):
    """An image the set's manifest no longer names is the user's: a new set that would
    write its own image there is refused before any work, naming it, the set as it was."""
    folder = tmp_path / "set"
    assert rotvis("simulate", *QUICK_SET, "-o", folder).returncode == 0
    manifest = folder / "imageset.yaml"
    document = yaml.safe_load(manifest.read_text())
    dropped = document["frames"].pop(0)["image"]
    manifest.write_text(yaml.safe_dump(document, sort_keys=False))
    (folder / dropped).write_bytes(png_bytes())  # the user's own photograph, by that name
    before = {p: state(p) for p in folder.rglob("*") if p.is_file()}
    line = one_error_line(rotvis("simulate", *QUICK_SET, "-o", folder), 2)
    assert dropped in line and "not the simulated set's own" in line
    assert {p: state(p) for p in folder.rglob("*") if p.is_file()} == before


# --- a calibration file: what is not one is left alone; rewriting one loses nothing -----

@pytest.fixture(scope="module")
def main_intrinsics(small_intrinsics, tmp_path_factory, twin_detections):
    """calibration.yaml with the main camera's intrinsics, by `rotvis intrinsics` (its
    detections from the run's shared cache, `shared_detections`)."""
    calibration = tmp_path_factory.mktemp("calibrated") / "calibration.yaml"
    result = rotvis("intrinsics", small_intrinsics, "-o", calibration, "-q",
                    env={"ROTVIS_CACHE_DIR": str(twin_detections)})
    assert result.returncode == 0, result.stderr
    return calibration


def test_an_image_given_as_the_calibration_file_is_not_one_and_stays(small_intrinsics,
                                                                     tmp_path):
    photo = tmp_path / "photo.png"
    photo.write_bytes(png_bytes())
    before = state(photo)
    for args in (("intrinsics", small_intrinsics, "-o", photo, "-q"), ("moved", photo)):
        line = one_error_line(rotvis(*args), 2)
        assert f"{photo}: not a calibration file" in line, line
    assert state(photo) == before


def test_moved_of_an_unknown_camera_names_the_files_cameras_and_leaves_it(main_intrinsics,
                                                                         tmp_path):
    calibration = Path(shutil.copy2(main_intrinsics, tmp_path / "calibration.yaml"))
    before = state(calibration)
    line = one_error_line(rotvis("moved", calibration, "--camera", "ghost"), 2)
    assert "ghost" in line and "its cameras: main" in line, line
    assert state(calibration) == before


def test_moved_of_a_file_that_does_not_exist_says_so(tmp_path):
    folder = tmp_path / "empty"
    folder.mkdir()
    line = one_error_line(rotvis("moved", folder / "calibration.yaml"), 2)
    assert f"{folder / 'calibration.yaml'}: file not found" in line, line
    assert list(folder.iterdir()) == []  # nothing made there, not even a lock


# --- the detection cache: an entry that does not match its checksum is not taken -------

def test_cache_entries_edited_so_that_they_still_parse_are_detected_again(small_intrinsics,
                                                                          tmp_path):
    cache = tmp_path / "cache"
    env = {"ROTVIS_CACHE_DIR": str(cache)}

    def intrinsics(name: str) -> tuple[list, str]:
        output = tmp_path / name
        result = rotvis("intrinsics", small_intrinsics, "-o", output, "-q", env=env)
        assert result.returncode == 0, result.stderr
        return yaml.safe_load(output.read_text())["cameras"]["main"]["camera_matrix"], \
            result.stderr

    honest, _ = intrinsics("first.yaml")
    entries = sorted(cache.glob("*.json"))
    assert len(entries) == 15
    for entry in entries:  # the points shrunk about a corner: still a board, a wrong one
        document = json.loads(entry.read_text())
        document["points_px"] = (np.array(document["points_px"]) * 0.1 + 5).tolist()
        entry.write_text(json.dumps(document))
    again, warnings = intrinsics("second.yaml")
    assert np.allclose(again, honest, rtol=1e-9), (again, honest)
    for entry in entries:
        assert f"{entry} does not match its checksum" in warnings, warnings
    third, warnings = intrinsics("third.yaml")  # the entries written again are taken
    assert "checksum" not in warnings and np.allclose(third, honest, rtol=1e-9)


def test_a_calibration_file_is_synced_before_it_takes_its_name_a_cache_entry_is_not(
        small_intrinsics, tmp_path, monkeypatch):
    """A calibration file reaches the disk before it replaces the old one (a power cut
    leaves one or the other); a detection cache entry does not wait for the disk: a
    detection makes it again, and its checksum refuses a damaged one (the test above)."""
    from core.calibration.document import load_calibration, save_calibration
    from core.detection.images import detect_files
    from core.formats.imageset import load_imageset
    from core.jobs import run_job

    synced = []
    real_fsync = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(os.fstat(fd).st_ino),
                                                 real_fsync(fd))[1])  # the file, renamed or not
    imageset = load_imageset(small_intrinsics / "imageset.yaml")
    tasks = [(str(imageset.folder / f.image), imageset.targets[f.target], f.image)
             for f in imageset.frames[:3]]
    run_job(detect_files(tasks, workers=1, cache_folder=str(tmp_path / "cache")))
    assert len(list((tmp_path / "cache").glob("*.json"))) == 3 and synced == []
    save_calibration(tmp_path / "calibration.yaml",
                     load_calibration(small_intrinsics / "truth.yaml"))
    assert synced == [(tmp_path / "calibration.yaml").stat().st_ino]


def key_tree(path: Path) -> set[str]:
    """Every key of a YAML file, by dotted path."""

    def keys(value, prefix: str) -> set[str]:
        if not isinstance(value, dict):
            return set()
        return {f"{prefix}{k}" for k in value} | {
            key for k, v in value.items() for key in keys(v, f"{prefix}{k}.")}

    return keys(yaml.safe_load(path.read_text()), "")


@pytest.mark.xdist_group("every-section")
def test_a_merge_and_moved_keep_every_key_rotvis_wrote(rendered, twin_detections, tmp_path):
    """A calibration file with every section rotvis writes, made by `rotvis batch` on
    three twin sets (the cameras' true intrinsics given, the detections from the run's
    shared cache, `shared_detections`): the rig, the registration and the axes, then the
    offset, then the positions, each merged into the file; neither that merge nor
    `rotvis moved` drops a key that was there (they only add the state)."""
    axes, offset = rendered("axes", 5), rendered("offset", 3, sweep_deg=(-9.0, 9.0, 1.5))
    localize = rendered("localize", 3)
    truth = yaml.safe_load((axes / "truth.yaml").read_text())
    intrinsics = tmp_path / "intrinsics.yaml"
    intrinsics.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {
        name: {k: v for k, v in entry.items() if k != "pose_in_reference"}
        for name, entry in truth["cameras"].items()}}))
    calibration = tmp_path / "calibration.yaml"
    for folder, extra in ((axes, ["--calib", intrinsics]), (offset, []), (localize, [])):
        result = rotvis("batch", folder, "-o", calibration, "-q", *extra,
                        env={"ROTVIS_CACHE_DIR": str(twin_detections)})
        assert result.returncode == 0, result.stderr
        if folder == offset:
            before_merge = key_tree(calibration)
    assert {"cameras.aux2.pose_in_reference", "rig", "main_in_reference", "turntable",
            "offset.methods.adjustment.distance_mm", "localization"} <= key_tree(calibration)
    assert before_merge - key_tree(calibration) == set()
    before_moved = key_tree(calibration)
    assert rotvis("moved", calibration).returncode == 0
    assert before_moved - key_tree(calibration) == set()
    assert "offset.stale_because" in key_tree(calibration)


# --- OS errors: a full disk, a read-only folder, a folder the user may not write --------

PATTERN = ["pattern", "--type", "chessboard", "--grid", "9x6", "--spacing", "20"]


@contextlib.contextmanager
def mounted(folder: Path, options: str):
    """A small tmpfs mounted at `folder` for the test (root, where mounting is allowed;
    the test skips, saying why, elsewhere)."""
    folder.mkdir(parents=True, exist_ok=True)
    result = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)],
                            capture_output=True, text=True)
    if result.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({result.stderr.strip() or 'not root'})")
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=True)


def filled(folder: Path) -> Path:
    """`folder`'s file system filled to the last byte by one file."""
    filler = folder / "filler"
    with open(filler, "wb", buffering=0) as f:
        try:
            while True:
                f.write(b"\0" * 1024)
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
    return filler


def test_a_full_disk_is_one_line_naming_the_file_and_leaves_nothing(small_intrinsics,
                                                                    tmp_path):
    with mounted(tmp_path / "disk", "size=64k") as disk:
        filler = filled(disk)
        output = disk / "calibration.yaml"
        line = one_error_line(rotvis("intrinsics", small_intrinsics, "-o", output, "-q"), 1)
        assert line == (f"rotvis: error: {output}: cannot be written (No space left on "
                        "device)"), line
        assert {p.name for p in disk.iterdir()} <= {filler.name, ".calibration.yaml.lock"}
        filler.unlink()  # room for the manifest, not for the images
        line = one_error_line(rotvis("simulate", *QUICK_SET, "-o", disk / "set"), 1)
        assert line.endswith(".png: cannot be written (No space left on device)"), line
        assert {p.name for p in disk.iterdir()} <= {".calibration.yaml.lock"}


def test_a_read_only_folder_is_refused_before_any_work(small_intrinsics, main_intrinsics,
                                                       tmp_path):
    cache = tmp_path / "cache"
    sequence = tmp_path / "sequence.yaml"  # the simulated turntable and camera
    sequence.write_text(yaml.safe_dump({
        "rotvis_sequence": 1, "turntable": {"driver": "sim", "axes": {"pan": "pan"}},
        "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
        "cameras": {"main": {"backend": "twin", "target": "wall"}},
        "shots": [{"role": "offset", "target": "wall", "cameras": ["main"], "pan_deg": 0}]}))
    with mounted(tmp_path / "ro", "ro,size=64k") as folder:
        output = folder / "calibration.yaml"
        for command in (["intrinsics", small_intrinsics, "-o", output, "-q"],
                        ["batch", small_intrinsics, "-o", output, "-q"],
                        ["report", main_intrinsics, "-o", folder / "report.html"],
                        ["export", main_intrinsics, "--format", "ros", "-o",
                         folder / "main.yaml"],
                        [*PATTERN, "-o", folder / "board.svg"],
                        ["simulate", *QUICK_SET, "-o", folder / "set"],
                        ["acquire", sequence, "-o", folder / "set", "-q"]):
            line = one_error_line(rotvis(*command, env={"ROTVIS_CACHE_DIR": str(cache)}), 2)
            assert f"rotvis: error: {folder}" in line and "Read-only" in line, line
        assert not cache.exists()  # no image was even detected
    # a calibration file on a read-only mount: `rotvis moved` says so, the file as it was
    writable, bound = tmp_path / "calibrated", tmp_path / "bound"
    writable.mkdir()
    calibration = Path(shutil.copy2(main_intrinsics, writable / "calibration.yaml"))
    bound.mkdir()
    if subprocess.run(["mount", "--bind", str(writable), str(bound)]).returncode != 0:
        pytest.skip("cannot bind-mount here")
    try:
        subprocess.run(["mount", "-o", "remount,bind,ro", str(bound)], check=True)
        line = one_error_line(rotvis("moved", bound / "calibration.yaml"), 2)
        assert f"{bound}: " in line and "Read-only" in line, line
    finally:
        subprocess.run(["umount", str(bound)], check=True)
    assert state(calibration)[0] == Path(main_intrinsics).read_bytes()


def _without_root_privilege() -> None:
    """In the child before it runs rotvis: root without the capabilities that let it
    write anywhere (CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, dropped from its bounding
    set), so that a folder of another user's is as closed to it as to any user. (The
    interpreter lives in root's home, which no other user may enter: running the command
    as `nobody` would not start it.)"""
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    for capability in (1, 2):  # CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH
        if libc.prctl(24, capability, 0, 0, 0) != 0:  # PR_CAPBSET_DROP
            raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def test_a_folder_the_user_may_not_write_is_refused_in_one_line(small_intrinsics, tmp_path):
    """A folder of nobody's, which the command's user may not write: refused, naming it,
    before any work, and nothing is left in it."""
    if os.geteuid() != 0:
        pytest.skip("taking root's right to write anywhere away needs root")
    theirs = tmp_path / "theirs"
    theirs.mkdir(mode=0o755)
    os.chown(theirs, 65534, 65534)
    cache = tmp_path / "cache"
    probe = subprocess.run(["touch", str(theirs / "probe")], preexec_fn=_without_root_privilege,
                           capture_output=True)
    if probe.returncode == 0 or b"ermission" not in probe.stderr:
        pytest.skip("root's capabilities cannot be dropped here")
    for command in ([*PATTERN, "-o", theirs / "board.svg"],
                    ["intrinsics", small_intrinsics, "-o", theirs / "calibration.yaml", "-q"],
                    ["simulate", *QUICK_SET, "-o", theirs / "set"]):
        result = subprocess.run([sys.executable, "-m", "app", *map(str, command)],
                                capture_output=True, text=True, timeout=600,
                                preexec_fn=_without_root_privilege,
                                env={**os.environ, "ROTVIS_CACHE_DIR": str(cache)})
        line = one_error_line(result, 2)
        assert f"rotvis: error: {theirs}" in line and "Permission denied" in line, line
    assert list(theirs.iterdir()) == []
    assert not cache.exists()  # no image was even detected
