"""The command line as a user meets it: exit codes, one-line errors, nothing half-written."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import cv2
import pytest
import yaml

from app.cli.main import main
from tests.conftest import write_manifest

LEFT = {"type": "chessboard", "grid": [9, 6], "spacing_mm": 1.0}


@pytest.fixture
def left_set(tmp_path, shared_data):
    """The OpenCV left images copied next to a manifest, so tests may spoil some."""
    folder = tmp_path / "left"
    (folder / "img").mkdir(parents=True)
    frames = []
    for p in sorted((shared_data / "opencv-chessboard-left").glob("*.jpg")):
        shutil.copy(p, folder / "img" / p.name)
        frames.append({"image": f"img/{p.name}", "camera": "main", "target": "board",
                       "role": "intrinsics"})
    write_manifest(folder, {"board": LEFT}, frames)
    return folder


def _run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_version():
    result = subprocess.run([sys.executable, "-m", "app", "--version"], capture_output=True,
                            text=True, check=True)
    assert result.stdout.startswith("rotvis ")


def test_intrinsics_json_and_rerun_from_cache(left_set, tmp_path, capsys):
    out = tmp_path / "calibration.yaml"
    code, stdout, _ = _run(["intrinsics", str(left_set), "-o", str(out), "--json", "-q"], capsys)
    assert code == 0
    result = json.loads(stdout)
    assert result["cameras"]["main"]["views_used"] == 13
    assert out.exists()
    from core.detection.images import DetectionCache
    cached = list(DetectionCache.default_folder().glob("*.json"))
    assert len(cached) == 13
    code, again, _ = _run(["intrinsics", str(left_set), "-o", str(out), "--json", "-q"], capsys)
    assert code == 0

    def results(document):  # a new result: the same numbers, its own identity and time
        return {name: {k: v for k, v in camera.items() if k != "provenance"}
                for name, camera in document["cameras"].items()}

    assert results(json.loads(again)) == results(result)


def test_bad_images_among_many_are_warnings(left_set, tmp_path, capsys):
    (left_set / "img" / "left03.jpg").unlink()  # missing
    data = (left_set / "img" / "left04.jpg").read_bytes()
    (left_set / "img" / "left04.jpg").write_bytes(data[: len(data) // 2])  # truncated
    (left_set / "img" / "left05.jpg").write_bytes(b"not an image at all")  # unreadable
    blank = cv2.imread(str(left_set / "img" / "left06.jpg"), cv2.IMREAD_GRAYSCALE) * 0 + 128
    cv2.imwrite(str(left_set / "img" / "left06.jpg"), blank)  # no target in it
    out = tmp_path / "calibration.yaml"
    code, _, err = _run(["intrinsics", str(left_set), "-o", str(out), "-q"], capsys)
    assert code == 0
    assert "left03.jpg: file not found" in err
    assert "left04.jpg: truncated JPEG file" in err
    assert "left05.jpg: not an image file" in err
    assert "left06.jpg: no 9x6 chessboard found" in err
    assert yaml.safe_load(out.read_text())["cameras"]["main"]["views_used"] == 9
    code, stdout, _ = _run(["intrinsics", str(left_set), "-o", str(out), "-q", "--json"], capsys)
    images = {i["image"]: i for i in json.loads(stdout)["images"]}
    assert len(images) == 13 and images["img/left01.jpg"] == {"image": "img/left01.jpg",
                                                               "found": True, "points": 54}
    assert images["img/left03.jpg"]["reason"] == "file not found"


@pytest.mark.parametrize("spoil, words", [
    (lambda d: d["targets"]["board"].update(grid=[12, 9]), "found in none of its 13 images"),
    (lambda d: d.update(frames=d["frames"][:2]), "2 usable view(s)"),
    (lambda d: d["frames"][0].update(camera="aux7"), "unknown camera 'aux7'"),
    (lambda d: d.update(rotvis_imageset=2), "newer rotvis"),
    (lambda d: d["frames"][3].update(pan_deg=float("nan")), "pan_deg must be a finite number"),
    (lambda d: d["frames"][3].update(tilt_deg=float("-inf")), "tilt_deg must be a finite"),
    (lambda d: d.clear() or d.update(ros={"image_width": 640}), "not a rotvis image set"),
])
def test_fatal_input_exits_2_and_writes_nothing(left_set, tmp_path, capsys, spoil, words):
    manifest = left_set / "imageset.yaml"
    doc = yaml.safe_load(manifest.read_text())
    spoil(doc)
    manifest.write_text(yaml.safe_dump(doc))
    out = tmp_path / "calibration.yaml"
    code, stdout, err = _run(["intrinsics", str(left_set), "-o", str(out), "-q"], capsys)
    assert code == 2
    assert words in err
    assert len(err.strip().splitlines()) == 1 and err.startswith("rotvis: error: ")
    assert not out.exists() and stdout == ""


def test_manifest_that_is_not_yaml_exits_2(tmp_path, capsys):
    (tmp_path / "imageset.yaml").write_text("frames: [\n")
    code, _, err = _run(["batch", str(tmp_path), "-o", str(tmp_path / "c.yaml")], capsys)
    assert code == 2 and "not valid YAML" in err
    assert not (tmp_path / "c.yaml").exists()


def test_output_of_another_program_is_not_overwritten(left_set, tmp_path, capsys):
    out = tmp_path / "camera.yaml"
    out.write_text("image_width: 640\ncamera_name: left\n")
    code, _, err = _run(["intrinsics", str(left_set), "-o", str(out), "-q"], capsys)
    assert code == 2 and "not a rotvis calibration file" in err
    assert out.read_text() == "image_width: 640\ncamera_name: left\n"


def test_rerun_keeps_other_sections(left_set, tmp_path, capsys):
    out = tmp_path / "calibration.yaml"
    out.write_text("rotvis_calibration: 1\nrig_reference: aux1\n"
                   "cameras: {main: {pose_in_reference: {R: [[1,0,0],[0,1,0],[0,0,1]], "
                   "t: [1, 2, 3]}}}\n")
    assert _run(["batch", str(left_set), "-o", str(out), "-q"], capsys)[0] == 0
    doc = yaml.safe_load(out.read_text())
    assert doc["rig_reference"] == "aux1"
    assert doc["cameras"]["main"]["pose_in_reference"]["t"] == [1, 2, 3]
    assert doc["cameras"]["main"]["views_used"] == 13


def test_export_both_formats(left_set, tmp_path, capsys):
    calib = tmp_path / "calibration.yaml"
    assert _run(["batch", str(left_set), "-o", str(calib), "-q"], capsys)[0] == 0
    opencv, ros = tmp_path / "main.xml", tmp_path / "main_ros.yaml"
    assert _run(["export", str(calib), "--format", "opencv", "-o", str(opencv)], capsys)[0] == 0
    fs = cv2.FileStorage(str(opencv), cv2.FILE_STORAGE_READ)
    assert fs.getNode("camera_matrix").mat().shape == (3, 3)
    assert _run(["export", str(calib), "--format", "ros", "-o", str(ros)], capsys)[0] == 0
    assert yaml.safe_load(ros.read_text())["camera_name"] == "main"
    code, _, err = _run(["export", str(calib), "--format", "ros", "-o", str(ros), "--camera",
                         "aux3"], capsys)
    assert code == 2 and "aux3" in err


def test_kalibr_takes_the_intrinsics_of_the_model_its_refusal_names(left_set, tmp_path,
                                                                     capsys):
    calib, camchain = tmp_path / "calibration.yaml", tmp_path / "camchain.yaml"
    assert _run(["intrinsics", str(left_set), "-o", str(calib), "-q"], capsys)[0] == 0
    code, _, err = _run(["export", str(calib), "--format", "kalibr", "-o", str(camchain)],
                        capsys)
    assert code == 2 and "no k3" in err and "--model radtan" in err
    assert _run(["intrinsics", str(left_set), "-o", str(calib), "--model", "radtan", "-q"],
                capsys)[0] == 0
    assert _run(["export", str(calib), "--format", "kalibr", "-o", str(camchain)],
                capsys)[0] == 0
    cam0 = yaml.safe_load(camchain.read_text())["cam0"]
    assert cam0["distortion_model"] == "radtan" and len(cam0["distortion_coeffs"]) == 4


def test_bad_arguments_exit_2(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["intrinsics"])
    assert exit_info.value.code == 2
    assert "rotvis: error:" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:
        main(["export", "x.yaml", "--format", "matlab", "-o", "y"])
    assert exit_info.value.code == 2


@pytest.mark.parametrize("step", ["rig", "axes", "offset"])
def test_a_step_without_its_frames(left_set, tmp_path, capsys, step):
    out = tmp_path / "c.yaml"
    code, _, err = _run([step, str(left_set), "-o", str(out), "-q"], capsys)
    assert code == 2 and f"no frames for the {step} step" in err and not out.exists()


def test_progress_in_a_log_shows_a_long_stage_working():
    """Not a terminal: a line when a stage ends, and one every few seconds while it runs
    (a 460 s fit had shown nothing)."""
    import io
    import time

    from app.cli.progress import TerminalProgress
    from core.jobs import Progress

    stream = io.StringIO()
    progress = TerminalProgress(stream, heartbeat_s=0.2)
    progress(Progress("detecting", 3, 3))
    progress(Progress("fitting", 0, 1))
    time.sleep(0.7)
    progress(Progress("fitting", 1, 1))
    time.sleep(0.5)  # nothing runs: no more lines
    progress.close()
    lines = stream.getvalue().splitlines()
    assert lines[0] == "detecting: 3/3" and lines[-1] == "fitting: 1/1"
    beats = lines[1:-1]
    assert 2 <= len(beats) <= 4 and all(b.startswith("fitting: 0/1 (") for b in beats)


def test_gui_without_a_display_says_what_it_needs_in_one_line(tmp_path):
    import os

    environment = {k: v for k, v in os.environ.items()
                   if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    environment["HOME"] = str(tmp_path)  # no settings of the user's are touched
    done = subprocess.run([sys.executable, "-m", "app", "gui", "--sim"], env=environment,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and "needs a display" in done.stderr
    assert "xvfb-run" in done.stderr and "core dumped" not in done.stderr


def test_gui_on_a_rig_description_that_does_not_read_says_so_before_qt_starts(tmp_path,
                                                                             capsys):
    """`rotvis gui --rig` reads the rig the simulated rig is to show before the window
    opens: a file that is not there, or not a rig, is one line naming it (exit 2)."""
    broken = tmp_path / "rig.yaml"
    broken.write_text("rotvis_rig: 1\ncameras: {}\n")
    for path in (tmp_path / "no-rig.yaml", broken):
        assert main(["gui", "--sim", "--rig", str(path)]) == 2
        out, err = capsys.readouterr()
        assert out == "" and err.count("\n") == 1 and err.startswith("rotvis: error: ")
        assert str(path) in err


def test_gui_on_a_display_that_no_server_answers_says_so_in_one_line(tmp_path):
    """Defect 17: DISPLAY=:99 with no X server behind it aborted `rotvis gui` (rc 134, a
    core dump) with Qt's hint about xcb-cursor0; it says in one line that no server
    answers on that display."""
    import os
    import shutil
    from pathlib import Path

    if Path("/tmp/.X11-unix/X99").exists():
        pytest.skip("an X server may listen on :99 here")
    environment = {k: v for k, v in os.environ.items()
                   if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    environment.update(HOME=str(tmp_path), DISPLAY=":99")
    rotvis = shutil.which("rotvis", path=str(Path(sys.executable).parent))
    command = [rotvis] if rotvis else [sys.executable, "-m", "app"]
    done = subprocess.run([*command, "gui", "--sim"], env=environment, capture_output=True,
                          text=True, timeout=60)
    assert done.returncode in (1, 2) and done.stdout == ""
    [line] = done.stderr.splitlines()
    assert line.startswith("rotvis: error: no X server answers on DISPLAY=:99 "), line
    assert "xcb-cursor" not in line and "xvfb-run" in line


def test_a_display_is_asked_whether_its_server_answers_only_where_qt_uses_it(tmp_path):
    import socket

    from app.gui.launch import silent_display

    folder = tmp_path / "x11"
    folder.mkdir()
    assert "DISPLAY=:7 " in silent_display({"DISPLAY": ":7"}, "linux", str(folder))
    assert "DISPLAY=:7.0 " in silent_display({"DISPLAY": ":7.0", "QT_QPA_PLATFORM": "xcb"},
                                             "linux", str(folder))
    assert "names no display" in silent_display({"DISPLAY": "seven"}, "linux", str(folder))
    with socket.socket(socket.AF_UNIX) as server:
        server.bind(str(folder / "X7"))
        server.listen()
        assert silent_display({"DISPLAY": ":7"}, "linux", str(folder)) is None
        assert silent_display({"DISPLAY": "unix:7.0"}, "linux", str(folder)) is None
    for environment in ({"DISPLAY": ":7", "QT_QPA_PLATFORM": "offscreen"},
                        {"DISPLAY": ":7", "WAYLAND_DISPLAY": "wayland-0"}, {}):
        assert silent_display(environment, "linux", str(folder)) is None
    assert silent_display({"DISPLAY": ":7"}, "win32", str(folder)) is None


def test_a_display_is_asked_for_only_where_qt_needs_one():
    from app.gui.launch import missing_display

    assert missing_display({}, "linux")
    assert missing_display({"DISPLAY": ":0"}, "linux") is None
    assert missing_display({"WAYLAND_DISPLAY": "wayland-0"}, "linux") is None
    assert missing_display({"QT_QPA_PLATFORM": "offscreen"}, "linux") is None
    assert missing_display({"QT_QPA_PLATFORM": "xcb", "WAYLAND_DISPLAY": "w"}, "linux")
    assert missing_display({"QT_QPA_PLATFORM": "wayland"}, "linux")
    assert missing_display({}, "win32") is None


def test_missing_images_are_named_when_no_image_gives_the_target(tmp_path, capsys,
                                                                  monkeypatch):
    """Defect 10: a manifest naming two files that are not there said only "the target was
    found in none of its 2 images"; the one-line error names both, by their reason, and
    several reasons are joined in that line."""
    monkeypatch.chdir(tmp_path)  # images are named from the working folder
    folder = tmp_path / "set"
    frames = [{"image": f"img/{name}", "camera": "main", "target": "board",
               "role": "intrinsics"} for name in ("a.png", "b.png")]
    write_manifest(folder, {"board": LEFT}, frames)
    out = tmp_path / "c.yaml"
    code, _, err = _run(["batch", str(folder), "-o", str(out), "-q"], capsys)
    assert code == 2 and not out.exists()
    [line] = err.splitlines()
    assert line.startswith("rotvis: error: camera main: none of its 2 images could be read: ")
    assert "file not found (2: set/img/a.png, set/img/b.png)" in line
    assert "check the target's type and grid" not in line
    (folder / "img").mkdir()
    (folder / "img" / "b.png").write_bytes(b"")
    code, _, err = _run(["batch", str(folder), "-o", str(out), "-q"], capsys)
    assert code == 2 and not out.exists()
    [line] = err.splitlines()
    assert line.startswith("rotvis: error: camera main: none of its 2 images could be read: ")
    assert "file not found (1: set/img/a.png)" in line
    assert "empty file (1: set/img/b.png)" in line


@pytest.fixture
def guarded_x_server(tmp_path):
    """A real X server (Xvfb) that lets in only the clients with its cookie: yields its
    display and the authority file that holds the cookie."""
    import secrets
    import shutil
    import time
    from pathlib import Path

    if not (shutil.which("Xvfb") and shutil.which("xauth")):
        pytest.skip("needs Xvfb and xauth (Debian's xvfb and xauth packages)")
    number = next(n for n in range(140, 200) if not Path(f"/tmp/.X11-unix/X{n}").exists()
                  and not Path(f"/tmp/.X{n}-lock").exists())
    authority = tmp_path / "Xauthority"
    subprocess.run(["xauth", "-f", str(authority), "add", f":{number}", ".",
                    secrets.token_hex(16)], check=True, capture_output=True)
    server = subprocess.Popen(["Xvfb", f":{number}", "-auth", str(authority), "-nolisten",
                               "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 20
        while not Path(f"/tmp/.X11-unix/X{number}").exists():
            assert server.poll() is None and time.monotonic() < deadline, "Xvfb did not start"
            time.sleep(0.05)
        yield f":{number}", authority
    finally:
        server.terminate()
        server.wait(10)


def test_a_display_whose_server_refuses_the_client_is_said_in_one_line(guarded_x_server,
                                                                       tmp_path):
    """An X server that listens but refuses rotvis (no cookie for it in XAUTHORITY) made
    Qt abort the process (rc 134) with its hint about xcb-cursor0, as with no server at
    all: one line says that the server refuses the connection; with the cookie the
    application starts."""
    import os

    from app.gui.launch import refused_display

    display, authority = guarded_x_server
    empty = tmp_path / "no-cookie"
    empty.write_bytes(b"")
    environment = {k: v for k, v in os.environ.items()
                   if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    environment.update(HOME=str(tmp_path), DISPLAY=display, XAUTHORITY=str(empty))
    done = subprocess.run([sys.executable, "-m", "app", "gui", "--sim", "--screenshot",
                           str(tmp_path / "shots")], env=environment, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 2 and done.stdout == ""
    [line] = done.stderr.splitlines()
    assert line.startswith(f"rotvis: error: the X server of DISPLAY={display} refuses the "
                           "connection"), line
    assert "xcb-cursor" not in line and str(empty) in line and "uthoriz" in line
    environment["XAUTHORITY"] = str(authority)
    done = subprocess.run([sys.executable, "-m", "app", "gui", "--sim", "--screenshot",
                           str(tmp_path / "shots")], env=environment, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "shots" / "main_window.png").is_file()
    os.environ["XAUTHORITY"], previous = str(authority), os.environ.get("XAUTHORITY")
    try:
        assert refused_display(display) is None
    finally:
        os.environ.pop("XAUTHORITY") if previous is None else os.environ.update(
            XAUTHORITY=previous)


def test_a_listener_that_never_answers_as_an_x_server_is_said_in_bounded_time():
    import socket

    from app.gui.launch import refused_display

    with socket.socket() as listener:
        listener.bind(("127.0.0.1", 0))
        listener.listen()
        port = listener.getsockname()[1]
        if port < 6000:
            pytest.skip("the free port is below X11's 6000 + N")
        said = refused_display(f"127.0.0.1:{port - 6000}", timeout_s=0.5)
    assert said.startswith(f"the X server of DISPLAY=127.0.0.1:{port - 6000} does not "
                           "answer within 0.5 s")
