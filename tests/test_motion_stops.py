"""Motion stops when rotvis stops: Ctrl-C, SIGTERM or SIGHUP sent to `rotvis device move`,
`device home`, `acquire` or `align` while an axis moves, or the controller's answer
turning to noise in the middle of the move, halts the axis before rotvis exits, and
rotvis says where it stood (exit status 1); a controller that is gone or silent is said
not to be stopped, without a hang. The desktop application closed (its window, or
SIGTERM and SIGHUP) while a wizard moves the rig halts it too.

Real processes, real signals, the emulated controllers on pseudo-terminals served in
this process (`PtyServer`), so that each test reads the emulator's axis after rotvis has
exited, twice half a second apart: it stands still, within what 100 ms of travel at the
emulator's speed allows past where it was when the signal went."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from devices.emulators.grbl import AXES as GRBL_AXES
from devices.emulators.grbl import GrblEmulator
from devices.emulators.pi_gcs import PiGcsEmulator
from devices.emulators.pty_server import PtyServer
from tests.conftest import interruptible_by_ctrl_c

STOPPED_WITHIN_S = 0.1  # the bound: every axis still this soon after the ending
STILL_FOR_S = 0.5  # the axis is read twice this far apart after rotvis has exited
STARTED_WITHIN_S = 120  # generous: python -m app starts in about a second alone
ENDINGS = {"SIGINT": signal.SIGINT, "SIGTERM": signal.SIGTERM, "SIGHUP": signal.SIGHUP}


class Emulated:
    """A controller emulated on a pseudo-terminal, its axis `axis` ready to move (homed,
    servo on) and read from the emulator itself: `position()` in its unit, `speed` its
    unit per second."""

    def __init__(self, driver: str):
        self.driver = driver
        if driver == "pi-gcs":
            emulator, self.axis, self.target = PiGcsEmulator(), "1", 120.0
            for stage in emulator.axes.values():  # as `rotvis device home` leaves them
                stage.servo = stage.referenced = True
            self.speed = emulator.axes["1"].velocity
        else:
            emulator, self.axis, self.target = GrblEmulator(), "X", -300.0
            emulator.state = "Idle"  # as `$H` leaves it
            self.speed = emulator.settings[110] / 60.0
        self.server = PtyServer(emulator)

    def position(self) -> float:
        emulator = self.server.emulator
        if self.driver == "pi-gcs":
            return emulator.axes[self.axis].position(emulator.clock())
        return emulator.position()[GRBL_AXES.index(self.axis)]

    def wait_until_moving(self, process: subprocess.Popen) -> None:
        """Until the axis has left its start (the emulator says it moves)."""
        start, deadline = self.position(), time.monotonic() + STARTED_WITHIN_S
        while self.position() == start:
            assert process.poll() is None, process.communicate()
            assert time.monotonic() < deadline, "the axis did not start moving"
            time.sleep(0.002)

    def close(self) -> None:
        self.server.close()


@pytest.fixture(params=["pi-gcs", "grbl"])
def emulated(request):
    controller = Emulated(request.param)
    yield controller
    controller.close()


def _rotvis(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "app", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=interruptible_by_ctrl_c)


def _move(emulated: Emulated) -> subprocess.Popen:
    return _rotvis("device", "move", "--driver", emulated.driver, "--port",
                   emulated.server.port, "--axis", emulated.axis, "--to",
                   f"{emulated.target:g}")


def _stood_still(emulated: Emulated, at_the_ending: float) -> float:
    """Check that the axis, read now (rotvis has exited) and half a second later, stands
    still within 100 ms of travel past where it was at the ending; the seconds of travel
    it made past it (the stop's latency)."""
    at_exit = emulated.position()
    time.sleep(STILL_FOR_S)
    assert emulated.position() == at_exit, "the axis goes on moving after rotvis exited"
    travelled_s = abs(at_exit - at_the_ending) / emulated.speed
    print(f"{emulated.driver}: stood still {1000 * travelled_s:.1f} ms of travel after the "
          "ending")
    assert travelled_s <= STOPPED_WITHIN_S
    assert at_exit != emulated.target
    return travelled_s


def _says_where_it_stood(line: str, emulated: Emulated) -> None:
    """`line` is rotvis's "stopped axis A at P UNIT", P where the emulator's axis is."""
    said = f"rotvis: {emulated.driver} at {emulated.server.port}: stopped axis {emulated.axis} at "
    assert line.startswith(said), line
    position, unit = line[len(said):].split()
    assert float(position) == pytest.approx(emulated.position(), abs=1e-3)
    assert unit == "deg"


@pytest.mark.parametrize("ending", ENDINGS.values(), ids=ENDINGS)
def test_a_signal_during_a_move_stops_the_axis_and_says_where(emulated, ending):
    process = _move(emulated)
    emulated.wait_until_moving(process)
    at_the_signal = emulated.position()
    process.send_signal(ending)
    _, err = process.communicate(timeout=30)
    _stood_still(emulated, at_the_signal)
    lines = err.splitlines()
    assert process.returncode == 1, err
    assert len(lines) == 2, err
    assert lines[0] == "rotvis: interrupted; nothing was written"
    _says_where_it_stood(lines[1], emulated)


def test_a_signal_during_homing_stops_the_axis():
    """`rotvis device home` on the PI controller, its axis finding its reference from
    170 deg (GRBL's emulated homing is over at once: nothing to interrupt)."""
    emulated = Emulated("pi-gcs")
    try:
        stage = emulated.server.emulator.axes["1"]
        stage.referenced, stage.start = False, 170.0
        stage.target, emulated.target = 170.0, 0.0  # the reference switch is at 0
        process = _rotvis("device", "home", "--driver", "pi-gcs", "--port",
                          emulated.server.port, "--axis", "1")
        emulated.wait_until_moving(process)
        at_the_signal = emulated.position()
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=30)
        _stood_still(emulated, at_the_signal)
        lines = err.splitlines()
        assert process.returncode == 1 and len(lines) == 2, err
        assert lines[0] == "rotvis: interrupted; nothing was written"
        _says_where_it_stood(lines[1], emulated)
    finally:
        emulated.close()


def test_noise_in_place_of_an_answer_during_a_move_stops_the_axis(emulated):
    """A device error raised inside the wait (the driver cannot read the answer to its
    poll): the axis halted before the error line."""
    process = _move(emulated)
    emulated.wait_until_moving(process)
    at_the_fault = emulated.position()
    emulated.server.garble_next()
    _, err = process.communicate(timeout=30)
    _stood_still(emulated, at_the_fault)
    lines = err.splitlines()
    assert process.returncode == 1 and len(lines) == 2, err
    assert lines[0].startswith(f"rotvis: device error: {emulated.driver} at ")
    _says_where_it_stood(lines[1], emulated)


def test_a_controller_gone_in_the_middle_of_a_move_is_said_not_stopped(emulated):
    """Hung up (a pulled cable): nothing can reach it; rotvis says so in one line and
    exits at once, without waiting for it."""
    process = _move(emulated)
    emulated.wait_until_moving(process)
    emulated.server.disconnect()
    _, err = process.communicate(timeout=30)
    lines = err.splitlines()
    assert process.returncode == 1 and len(lines) == 2, err
    assert "the connection was lost" in lines[0]
    assert lines[1] == (f"rotvis: {emulated.driver} at {emulated.server.port}: could not stop "
                        f"axis {emulated.axis} (the connection was lost (Input/output "
                        "error)); it may still be moving")


def test_a_controller_gone_silent_in_the_middle_of_a_move_is_said_not_stopped(emulated):
    """It no longer answers (nor obeys, as the emulator's mute does): rotvis waits for its
    answer as long as for any, once for the move and once for the stop, and says so."""
    process = _move(emulated)
    emulated.wait_until_moving(process)
    emulated.server.emulator.mute = True
    _, err = process.communicate(timeout=30)
    lines = err.splitlines()
    assert process.returncode == 1 and len(lines) == 2, err
    assert lines[0].endswith("no answer within 1 s")
    assert lines[1] == (f"rotvis: {emulated.driver} at {emulated.server.port}: could not stop "
                        f"axis {emulated.axis} (no answer within 1 s); it may still be moving")


def test_an_interrupted_acquisition_stops_the_turntable(tmp_path):
    """`rotvis acquire` over the emulated PI controller, the twin's camera taking the
    sweep: SIGINT while the turntable turns to the next shot."""
    emulated = Emulated("pi-gcs")
    try:
        emulated.server.emulator.axes["1"].velocity = emulated.speed = 20.0  # 2 s a move
        sequence = tmp_path / "sequence.yaml"
        sequence.write_text(yaml.safe_dump({
            "rotvis_sequence": 1,
            "turntable": {"driver": "pi-gcs", "port": emulated.server.port,
                          "axes": {"pan": "1", "tilt": "2"}},
            "settle_s": 0.0,
            "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
            "cameras": {"main": {"backend": "twin", "target": "wall"}},
            "shots": [{"role": "offset", "target": "wall", "cameras": ["main"],
                       "pan_deg": {"from": -40, "to": 40, "step": 40}}]}))
        process = _rotvis("acquire", str(sequence), "-o", str(tmp_path / "sweep"), "-q")
        emulated.wait_until_moving(process)
        at_the_signal = emulated.position()
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=60)
        _stood_still(emulated, at_the_signal)
        lines = err.splitlines()
        assert process.returncode == 1 and len(lines) == 2, err
        assert lines[0] == ("rotvis: interrupted; the image set keeps every shot taken; the "
                            "same command resumes it")
        _says_where_it_stood(lines[1], emulated)
    finally:
        emulated.close()


def test_an_interrupted_alignment_stops_the_stage(tmp_path):
    """`rotvis align` with the turntable and the translation stage each an emulated PI
    controller (the stage's x and z on its axes 1 and 2, at 5 mm/s): SIGINT while the
    stage carries the camera towards the axis after the first sweep."""
    from core.twin.rig import default_rig

    turntable, stage = Emulated("pi-gcs"), Emulated("pi-gcs")
    try:
        for axis in stage.server.emulator.axes.values():
            axis.velocity = 5.0
        stage.speed = 5.0
        model = default_rig().cameras["main"].model
        calibration = tmp_path / "calibration.yaml"
        calibration.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {"main": {
            "image_size": list(model.image_size),
            "camera_matrix": model.camera_matrix.tolist(),
            "dist_coeffs": model.dist_coeffs.tolist()}}}))
        sequence = tmp_path / "rig.yaml"
        sequence.write_text(yaml.safe_dump({
            "rotvis_sequence": 1, "settle_s": 0.0,
            "turntable": {"driver": "pi-gcs", "port": turntable.server.port,
                          "axes": {"pan": "1", "tilt": "2"}},
            "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
            "cameras": {"main": {"backend": "twin", "target": "wall"}},
            "alignment": {"stage": {"driver": "pi-gcs", "port": stage.server.port,
                                    "axes": {"x": "1", "z": "2"}},
                          "camera": "main", "target": "wall",
                          "pan_deg": {"from": -10, "to": 10, "step": 4},
                          "tolerance_mm": 0.5, "max_steps": 3}}))
        process = _rotvis("align", str(sequence), "--calib", str(calibration), "-q")
        stage.wait_until_moving(process)
        at_the_signal = stage.position()
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=60)
        _stood_still(stage, at_the_signal)
        lines = err.splitlines()
        assert process.returncode == 1 and len(lines) == 2, err
        assert lines[0] == "rotvis: interrupted; the log keeps every measurement made"
        _says_where_it_stood(lines[1], stage)
        assert (tmp_path / "alignment_log.yaml").exists()
    finally:
        turntable.close()
        stage.close()


# --- the desktop application ------------------------------------------------------------

def _pan(server) -> float:
    emulator = server.emulator
    return emulator.axes["1"].position(emulator.clock())


def _standing_after_close(window, qtbot, server, close) -> None:
    """The offset wizard's sweep under way on the emulated pan axis (3 deg/s), `close()`:
    the window goes, the axis stands still within 100 ms of travel of where it was."""
    from tests.test_gui_bench import _start_the_sweep

    _start_the_sweep(window, qtbot, server)
    at_the_close = _pan(server)
    close()
    qtbot.waitUntil(lambda: not window.isVisible(), timeout=10000)
    here = _pan(server)
    time.sleep(STILL_FOR_S)
    assert _pan(server) == here
    travelled_s = abs(here - at_the_close) / server.emulator.axes["1"].velocity
    print(f"the application: stood still {1000 * travelled_s:.1f} ms of travel after the "
          "close")
    assert travelled_s <= STOPPED_WITHIN_S
    said, = window.stopped_on_close
    assert said.startswith(f"pi-gcs at {server.port}: stopped axis 1 at ")
    assert float(said.split()[-2]) == pytest.approx(here, abs=1e-3)


def test_closing_the_application_while_a_wizard_moves_stops_the_rig(
        window, qtbot, pi_controller, twin_intrinsics):
    twin_intrinsics()
    _standing_after_close(window, qtbot, pi_controller, window.close)
    assert "stopped axis 1 at" in window.log_pane.toPlainText()


@pytest.mark.parametrize("ending", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
def test_a_signal_to_the_application_while_a_wizard_moves_stops_the_rig(
        window, qtbot, pi_controller, twin_intrinsics, ending):
    """As `rotvis gui` runs it (`app.gui.launch.closed_on_signals`): the signal closes
    the window, which stops the rig first."""
    from app.gui.launch import closed_on_signals

    twin_intrinsics()
    with closed_on_signals(window) as received:
        _standing_after_close(window, qtbot, pi_controller,
                              lambda: os.kill(os.getpid(), ending))
    assert received == [ending]


def test_rotvis_gui_ended_by_sigterm_exits_1_saying_so(tmp_path):
    """The process itself: SIGTERM closes the window and ends `rotvis gui` with one line
    and exit status 1 (it had gone on, the signal's handler never run inside Qt's loop)."""
    environment = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "HOME": str(tmp_path),
                   "XDG_CONFIG_HOME": str(tmp_path / "config")}
    process = subprocess.Popen([sys.executable, "-m", "app", "gui", "--sim"],
                               env=environment, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + STARTED_WITHIN_S
        while not (tmp_path / "rotvis-project").is_dir():  # the window opened its project
            assert process.poll() is None, process.communicate()
            assert time.monotonic() < deadline, "rotvis gui did not start"
            time.sleep(0.05)
        time.sleep(1.0)  # into Qt's event loop
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=60)
    finally:
        process.kill()
        process.wait()
    assert process.returncode == 1, err
    assert "Traceback" not in err  # only Qt's offscreen plugin's notices before the line
    assert err.splitlines()[-1] == "rotvis: interrupted; what the wizards took and wrote is kept"
