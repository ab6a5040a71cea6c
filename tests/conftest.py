"""Shared fixtures: the real photographs of ../shared/data, image-set factories, a clean cache."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml

SHARED_DATA = Path(__file__).resolve().parents[2] / "shared" / "data"

# pylon's camera emulator: five Basler cameras (a main camera and four auxiliary ones),
# read when pylon first loads; the emulator needs no network, and rotvis looks for network
# cameras only when asked
os.environ.setdefault("PYLON_CAMEMU", "5")

# rotvis's settings of the libraries it loads (one OpenBLAS thread a process, OpenCV's
# pixel limit: core/__init__.py) take effect only before numpy loads, and the test
# modules import numpy before core
import core  # noqa: E402, F401

RAY_MAPS = pytest.StashKey[str]()


def pytest_xdist_auto_num_workers(config):
    """`-n auto` (make test's): one test worker more than the processors there are to use
    (`core.workers.usable_cpus`). A fifth of the suite's time a worker waits without
    working (on emulated controllers and cameras at their own pace, on Qt's event loop,
    on its pools): with a worker a processor, one processor then idles. On 2 processors
    the whole suite took 5 min 38-52 s with 3 workers, 6 min 20-28 s with 2 (issue 32's
    fifth pass); 5 min 08 s to 6 min 10 s in seven runs with 3 at its sixth. Safe since
    the tests' window collects garbage as the application does (`window`)."""
    from core.workers import usable_cpus

    return usable_cpus() + 1


def pytest_configure(config):
    """The twin's ray maps kept for the whole run ($ROTVIS_RAY_CACHE_DIR,
    core.twin.render), in a folder of its own made by the process that starts the test
    workers (they and every process a test starts inherit it): a camera's rays are
    traced once, not once in every pool worker that renders it (70 times in a run,
    98 CPU s). A value of the caller's is kept, and its folder too."""
    import tempfile

    from core.twin.render import RAY_CACHE_ENV

    if not hasattr(config, "workerinput") and RAY_CACHE_ENV not in os.environ:
        config.stash[RAY_MAPS] = os.environ[RAY_CACHE_ENV] = tempfile.mkdtemp(
            prefix="rotvis-ray-maps-")


def pytest_unconfigure(config):
    """The run's ray maps (gigabytes) are removed when it ends."""
    import shutil

    if RAY_MAPS in config.stash:
        shutil.rmtree(config.stash[RAY_MAPS], ignore_errors=True)


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    """Every test gets its own detection cache, never the user's."""
    monkeypatch.setenv("ROTVIS_CACHE_DIR", str(tmp_path / "detection-cache"))


REQUIRE_SHARED_DATA = "ROTVIS_REQUIRE_SHARED_DATA"  # set to 1 where the photographs must be


# The tests that take longest, longest first: the seconds each took (a module's or a
# group's together; setup, call, teardown) in a whole run with three test workers on 2
# processors (issue 32's sixth pass, build/test-sets kept; the first test of a `rendered`
# set waits for its render). The test workers take the tests in collection order:
# started first, these run beside the many short ones, not alone on one worker at the end
# while the others idle (in that run the three workers ended within 2 s of each other).
LONG_FIRST = (
    "tests/test_stale_and_provenance.py::test_stale_axes_are_refused_until_taken_again",  # 57
    "tests/test_photographic_effects.py::test_the_sigma_under_glare_is_honest_over_seeded",  # 56
    "tests/test_pylon_camera.py::test_the_simulated_rig_through_five_emulated_cameras",  # 47
    "tests/test_axes_wizard.py::test_the_whole_procedure_on_the_simulated_rig",  # 42
    "tests/test_gui_calibration.py::test_alignment_then_localization_refuses_stale_axes",  # 34
    "tests/test_joint_honesty.py::test_every_sigma_of_the_joint_adjustment_is_honest",  # 34
    "tests/test_joint_honesty.py::test_a_later_localization",  # next: its module's `solved`
    "tests/test_gui.py::test_rig_and_axes_from_the_simulated_rig",  # 30
    "tests/test_urdf_against_truth.py::",  # 26
    "tests/test_nothing_lost.py::test_a_merge_and_moved_keep_every_key_rotvis_wrote",  # 19
    "tests/test_gui.py::test_offset_on_a_pi_controller_with_a_manual_stage",  # 17
    "tests/test_axes_wizard.py::test_the_procedure_through_five_emulated_basler_cameras",  # 17
    "tests/test_gui.py::test_offset_sweep_result_and_alignment_on_the_simulated_rig",  # 15
    "tests/test_adjustment.py::test_a_sigma_from_few_clusters_is_widened",  # 14
    "tests/test_report.py::",  # 12
    "tests/test_gui_bench.py::test_the_plan_keeps_the_board_in_view_where_the_camera",  # 12
    "tests/test_joint_honesty.py::test_the_offset_sweep_alone_is_honest",  # 11
    "tests/test_offset.py::test_joint_fit_reaches_the_bound_and_is_honest",  # 10
    "tests/test_gui_bench.py::test_the_plan_is_the_sweeps_geometry_or_refused",  # 10
    "tests/test_processes.py::test_a_terminated_simulate_leaves_the_old_set_whole",  # 9
    "tests/test_gui.py::test_the_controller_stops_answering_in_the_middle_of_the_sweep",  # 8
    "tests/test_cancel_progress.py::",  # 8
    "tests/test_twin.py::test_offset_scenario_truth_and_determinism",  # 7
    "tests/test_axes.py::test_batch_rig_and_axes_on_the_twin",  # 7
    "tests/test_alignment.py::test_the_loop_puts_the_optical_centre_on_the_axis",  # 6
    "tests/test_capture_guide.py::test_the_hint_goes_from_the_empty_corners_to_tilts",  # 6
    "tests/test_gui.py::test_live_intrinsics_with_guidance_outliers_and_undistortion",  # 5
    "tests/test_twin.py::test_a_new_simulation_replaces_only_a_simulated_set",  # 5
    "tests/test_adjustment.py::test_the_covariance_is_honest_over_seeded_runs",  # 5
    "tests/test_detection.py::test_large_image_corners_to_hundredths_of_a_pixel",  # 5
    "tests/test_gui.py::test_intrinsics_from_the_simulated_rig_to_calibration_yaml",  # 4
    "tests/test_gui_calibration.py::test_no_wizard_deletes_or_overwrites_a_raw_image_set",  # 4
    "tests/test_localize.py::test_rotvis_localize_on_rendered_images",  # 4
    "tests/test_image_inputs.py::test_images_without_the_board_are_decided_about_quickly",  # 3
    "tests/test_axes.py::test_rig_uncertainty_enters_the_axes",  # 2
    "tests/test_axes.py::test_a_disagreeing_frame_is_left_out",  # 2
    "tests/test_twin.py::test_every_frame_holds_the_whole_target",  # 2
    "tests/test_export_rig.py::test_export_command_writes_each_rig_format",  # 1
    "tests/test_rig.py::test_rig_command_on_the_twin",  # 1
)


def _long_rank(nodeid: str) -> int:
    """The place of a test in LONG_FIRST; after all of them when it is not there."""
    return next((k for k, prefix in enumerate(LONG_FIRST) if nodeid.startswith(prefix)),
                len(LONG_FIRST))


def pytest_collection_modifyitems(items):
    """Every test that reads the photographs (through any fixture) is marked realdata;
    the long tests are put first (LONG_FIRST), the others keep their order."""
    for item in items:
        if "shared_data" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.realdata)
    items.sort(key=lambda item: _long_rank(item.nodeid))


@pytest.fixture
def shared_data():
    """The folder of real calibration photographs; tests skip where it is absent, and fail
    instead where $ROTVIS_REQUIRE_SHARED_DATA is 1 (a machine meant to have them)."""
    if not SHARED_DATA.is_dir():
        message = f"the shared photographs are not here ({SHARED_DATA} is absent)"
        if os.environ.get(REQUIRE_SHARED_DATA) == "1":
            pytest.fail(f"{message}, and {REQUIRE_SHARED_DATA}=1 says they must be")
        pytest.skip(message)
    return SHARED_DATA


def interruptible_by_ctrl_c() -> None:
    """For subprocess.Popen's preexec_fn: the child starts with SIGINT at its default and
    unblocked, as from a terminal, whatever disposition the test worker has come to
    (a child started with SIGINT ignored never raises KeyboardInterrupt: in one whole
    `make test`, after the long GUI tests had moved first, `rotvis device move` and
    `rotvis acquire` ran on to their ends through a Ctrl-C, where alone they stopped)."""
    import signal

    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def write_manifest(folder: Path, targets: dict, frames: list[dict], cameras=None) -> Path:
    """Write an imageset.yaml into `folder` and return its path."""
    cameras = cameras or {name: {} for name in dict.fromkeys(f["camera"] for f in frames)}
    doc = {"rotvis_imageset": 1, "targets": targets, "cameras": cameras, "frames": frames}
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "imageset.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


@pytest.fixture
def photo_set(tmp_path, shared_data):
    """Factory: an intrinsics image set of photographs from one shared folder."""

    def make(folder: str, target: dict, pattern: str = "*.jpg", camera: str = "main") -> Path:
        import shutil

        images = sorted((shared_data / folder).glob(pattern))
        assert images, f"no {pattern} in {folder}"
        into = tmp_path / f"set-{folder}"
        (into / "img").mkdir(parents=True)
        for image in images:  # a set holds its own images: the manifest may not name others
            shutil.copy(image, into / "img" / image.name)
        frames = [{"image": f"img/{p.name}", "camera": camera, "target": "board",
                   "role": "intrinsics"} for p in images]
        return write_manifest(into, {"board": target}, frames)

    return make


@pytest.fixture(scope="session")
def qapp(qapp):
    """pytest-qt's application, with the Chinese font registered as `rotvis gui` does at
    start-up (a machine without a Chinese font then shows the windows as operators see
    them)."""
    from app.gui.fonts import register_chinese_font

    register_chinese_font(qapp)
    return qapp


def half_resolution_rig():
    """The built-in rig with every camera at half its resolution in each direction: the
    same lenses, poses and views, a quarter of the pixels to render and detect. For the
    tests of a workflow whose checks hold at any resolution (`small_rig` marker); the
    figures tied to the built-in rig's accuracy are checked on the built-in rig itself."""
    from dataclasses import replace

    from core.twin.rig import default_rig

    rig = default_rig()
    return replace(rig, cameras={
        name: replace(camera, model=camera.model.resized(
            tuple(side // 2 for side in camera.model.image_size)))
        for name, camera in rig.cameras.items()})


@pytest.fixture
def window(qtbot, tmp_path, request):
    """The application's main window on the simulated rig, its settings and project in
    `tmp_path`, driven offscreen; with the `small_rig` marker, on `half_resolution_rig`.

    Python's garbage is collected as in the application (`collected_in_the_gui_thread`):
    on a timer of the UI thread, never by an automatic collection that an allocation
    starts in a job's thread or in the middle of a paint (one such ended a test worker
    in a segmentation fault, in a pyqtgraph paint while a job fitted). Afterwards the
    test's garbage is collected at once, from the fixture, and only then is automatic
    collection on again: turned on with all of it pending, the next allocation collects
    it wherever that is, and inside a Qt disconnect (the collector's timer destroyed)
    that deadlocked on Qt's own lock."""
    import gc

    from app.gui.launch import collected_in_the_gui_thread
    from app.gui.main_window import MainWindow
    from app.gui.qt import QtCore

    settings = QtCore.QSettings(str(tmp_path / "settings.ini"), QtCore.QSettings.IniFormat)
    settings.setValue("project", str(tmp_path / "project"))
    small = request.node.get_closest_marker("small_rig") is not None
    collector = collected_in_the_gui_thread()
    try:
        shown = MainWindow(settings=settings, rig=half_resolution_rig() if small else None)
        qtbot.addWidget(shown)
        shown.show()
        yield shown
        shown.pool.waitForDone(10000)
    finally:  # the window is closed: pytest-qt closes it before the fixtures' teardown
        collector.timer.stop()
        del collector
        gc.collect()
        gc.enable()


@pytest.fixture
def pi_controller(window, qtbot):
    """The window connected to a pi-gcs controller emulated on a real pseudo-terminal
    (pan "1", tilt "2"), the twin's cameras, no stage; homed. Yields the server."""
    from core.acquisition.hardware import hardware_from_document
    from devices.emulators.pi_gcs import PiGcsEmulator
    from devices.emulators.pty_server import PtyServer

    with PtyServer(PiGcsEmulator()) as server:
        config = hardware_from_document({
            "rotvis_hardware": 1,
            "turntable": {"driver": "pi-gcs", "port": server.port,
                          "axes": {"pan": "1", "tilt": "2"}},
            "cameras": {name: {"backend": "twin"} for name in ("main", "aux1")}})
        with qtbot.waitSignal(window.connection_tried, timeout=20000) as tried:
            window.connect_hardware(config)
        assert tried.args == [True] and window.devices.stage is None
        with qtbot.waitSignal(window.homed, timeout=30000) as homed:
            window.home_turntable()
        assert homed.args == [True]
        yield server
        window.pool.waitForDone(10000)


def intrinsics_wizard_on(window, image_set):
    """The window's intrinsics wizard on the saved image set `image_set` (its folder or
    manifest), Next pressed: calibrating it."""
    wizard = window.open_intrinsics()
    wizard.page(0).saved.setChecked(True)
    wizard.page(0).path.setText(str(image_set))
    wizard.next()
    return wizard


SIMULATED_SHOTS_WAIT_MS = 300_000  # rendering a set: seconds alone, far longer when
# the other test workers' pools share the two processors


def simulated_intrinsics_source(wizard, qtbot):
    """Take the intrinsics wizard's images from the simulated rig (its first page's
    button) and wait until they are saved; on a timeout, say what the page showed."""
    from app.gui.qt import QtCore

    source = wizard.page(0)
    qtbot.mouseClick(source.simulate_button, QtCore.Qt.LeftButton)
    try:
        qtbot.waitUntil(source.isComplete, timeout=SIMULATED_SHOTS_WAIT_MS)
    except qtbot.TimeoutError:
        pytest.fail(f"the simulated rig's images never came: {source.status.text()!r}")
    return source


def twin_camera_entries(window, names) -> dict:
    """The simulated rig's true intrinsics of the cameras `names`, as a rotvis
    calibration file's `cameras` holds them."""
    cameras = {}
    for name in names:
        model = window.devices.rig.cameras[name].model
        cameras[name] = {"image_size": list(model.image_size),
                         "camera_matrix": model.camera_matrix.tolist(),
                         "dist_coeffs": model.dist_coeffs.tolist()}
    return cameras


@pytest.fixture
def twin_intrinsics(window):
    """Write the project's calibration.yaml with the twin's intrinsics of the cameras
    named (as if the intrinsics wizard had run for each) and any further `sections`."""
    def write(names=("main",), **sections) -> None:
        (window.project / "calibration.yaml").write_text(yaml.safe_dump({
            "rotvis_calibration": 1, "cameras": twin_camera_entries(window, names),
            **sections}))

    return write


# what a rendered set depends on: a change in any of these renders the sets again
RENDER_SOURCES = ("core/twin", "core/geometry", "core/calibration", "core/formats",
                  "core/files.py", "core/jobs.py")
RENDERED_SETS = Path(__file__).resolve().parents[1] / "build" / "test-sets"


def _sources_digest() -> str:
    import hashlib

    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for source in RENDER_SOURCES:
        for path in sorted((root / source).rglob("*.py")) if (root / source).is_dir() else [
                root / source]:
            digest.update(path.relative_to(root).as_posix().encode() + path.read_bytes())
    return digest.hexdigest()[:16]


@pytest.fixture(scope="session")
def rendered():
    """Factory: the folder of a twin scenario, rendered once and kept in build/test-sets
    (a render takes up to half a minute): shared by every test and test worker that asks
    for the same one, and by later runs while the twin's code is unchanged (the folder is
    named after a digest of it). Read it; copy it first to change anything (`copied`)."""
    import fcntl
    import hashlib
    import shutil

    from core.jobs import run_job
    from core.twin.scenarios import SimulationOptions, simulate

    root = RENDERED_SETS / _sources_digest()
    root.mkdir(parents=True, exist_ok=True)
    for old in RENDERED_SETS.iterdir():  # sets of an earlier twin are of no more use
        if old.is_dir() and old != root:
            shutil.rmtree(old, ignore_errors=True)

    def render(scenario: str, seed: int = 0, **options) -> Path:
        def named(value) -> str:  # a long value (a plan's choices) by a digest of it
            text = str(value).replace(" ", "").replace("/", "_")
            return text if len(text) <= 40 else hashlib.sha256(text.encode()).hexdigest()[:12]

        key = "-".join([scenario, str(seed)] + [f"{k}={named(v)}"
                                                 for k, v in sorted(options.items())])
        folder = root / key
        with open(root / f"{folder.name}.lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # one worker renders, the others wait for it
            if not (folder / "truth.yaml").exists():
                shutil.rmtree(folder, ignore_errors=True)  # a render stopped part way
                run_job(simulate(scenario, folder, seed, SimulationOptions(**options)))
        return folder

    return render


@pytest.fixture(scope="session")
def small_intrinsics(rendered):
    """The twin's intrinsics scenario (seed 2) at 640 x 512 px: 15 views, a quarter of
    the full size's pixels to render and detect, for the tests whose checks do not depend
    on the image size (read it; `copied` to change it)."""
    return rendered("intrinsics", 2, image_size=(640, 512))


@pytest.fixture(scope="session")
def twin_detections(tmp_path_factory) -> Path:
    """The folder of the detection cache that `shared_detections` gives: one for the whole
    run, shared by its test workers (pytest-xdist gives each worker a folder of its own
    inside the run's, whose parent is the run's), so that a set's images are detected
    once in a run and not once a worker (writes are atomic: `write_atomically`). Kept for
    the run only: the entries name a detector version that a change to the detector
    need not raise."""
    run = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        run = run.parent
    folder = run / "twin-detections"
    folder.mkdir(exist_ok=True)
    return folder


@pytest.fixture
def shared_detections(twin_detections, monkeypatch):
    """One detection cache, in place of the test's own, for the tests of what comes after
    detection on the `rendered` sets (or copies of them: an entry is of an image's bytes):
    the first of them in a run detects a set's images, the others take its detections,
    as a rerun does (the axes set's 118 images cost a minute and a half of CPU a time).
    Detection on these images, and the cache itself, are checked by tests of their own
    (test_render, test_cancel_progress, test_cli's rerun, test_nothing_lost's edited
    entries)."""
    monkeypatch.setenv("ROTVIS_CACHE_DIR", str(twin_detections))


def copied(folder: Path, into: Path) -> Path:
    """A copy of a rendered set in `into`, to change."""
    import shutil

    return Path(shutil.copytree(folder, into / folder.name))
