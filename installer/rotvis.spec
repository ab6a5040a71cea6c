# PyInstaller specification of the rotvis bundle: one folder, `rotvis` (a console
# program: the command line, and the desktop application as `rotvis gui`) and, on
# Windows, `rotvis-gui` (the same program without a console window, running `rotvis gui`).
#
# Built by installer/build.py (make installer), which passes the output folders:
#
#     pyinstaller --noconfirm --distpath build/installer --workpath build/installer/work \
#         installer/rotvis.spec
#
# The same file builds on Linux and on Windows. What rotvis does not use is left out (see
# EXCLUDES and _unused), so that the bundle stays small.
# ruff: noqa: F821  (PyInstaller runs this with Analysis, PYZ, EXE, COLLECT, SPECPATH defined)

import importlib.util
import sys
from pathlib import Path

ROOT = Path(SPECPATH).resolve().parent
WINDOWS = sys.platform == "win32"
# The executable's icon: Windows only (Linux has the .desktop entry's, rotvis.png).
ICON = str(ROOT / "resources" / "icons" / "rotvis.ico") if WINDOWS else None

# Modules rotvis never imports that something it imports could pull in: the test and
# development tools of the virtual environment (pytest's chain reaches in through
# scipy._lib._testutils), other GUI toolkits and notebooks, the parts of SciPy beyond
# optimize, sparse, spatial and linalg, pyqtgraph's extras (flowchart, canvas, console,
# Jupyter, examples) and the Qt modules rotvis does not use (the bundle then carries
# neither their libraries nor their plugins).
EXCLUDES = [
    # tests and development tools
    "pytest", "_pytest", "pytestqt", "pluggy", "iniconfig", "pygments",
    "importlinter", "grimp", "rich", "click", "markdown_it", "mdurl",
    "setuptools", "pkg_resources", "distutils", "pip",
    "lib2to3", "pydoc_data", "test", "idlelib", "ensurepip", "venv",
    # other toolkits, plotting and notebooks
    "tkinter", "_tkinter", "turtle", "turtledemo", "matplotlib", "IPython", "ipykernel",
    "jupyter_client", "PyQt5", "PyQt6", "PySide2", "h5py", "pandas",
    # SciPy: rotvis uses optimize (least_squares), sparse, spatial.transform, linalg
    "scipy.stats", "scipy.signal", "scipy.integrate", "scipy.interpolate", "scipy.ndimage",
    "scipy.io", "scipy.odr", "scipy.cluster", "scipy.datasets", "scipy.misc",
    "scipy.differentiate",
    # pyqtgraph's extras (rotvis uses its plots, image views and opengl)
    "pyqtgraph.examples", "pyqtgraph.flowchart", "pyqtgraph.canvas", "pyqtgraph.console",
    "pyqtgraph.jupyter",
    # Qt modules rotvis does not import
    # (pyqtgraph tries QtTest for its own tests, and does without)
    "PySide6.QtNetwork", "PySide6.QtTest", "PySide6.QtQml", "PySide6.QtQuick",
    "PySide6.QtQuickWidgets", "PySide6.QtQuickControls2", "PySide6.QtWebEngineCore",
    "PySide6.QtWebEngineWidgets", "PySide6.QtWebEngineQuick", "PySide6.QtWebChannel",
    "PySide6.Qt3DCore", "PySide6.Qt3DRender", "PySide6.Qt3DExtras", "PySide6.QtCharts",
    "PySide6.QtDataVisualization", "PySide6.QtGraphs", "PySide6.QtMultimedia",
    "PySide6.QtMultimediaWidgets", "PySide6.QtPdf", "PySide6.QtPdfWidgets",
    "PySide6.QtDesigner", "PySide6.QtHelp", "PySide6.QtUiTools", "PySide6.QtSql",
    "PySide6.QtXml", "PySide6.QtConcurrent", "PySide6.QtPrintSupport", "PySide6.QtBluetooth",
    "PySide6.QtPositioning", "PySide6.QtLocation", "PySide6.QtSerialPort",
    "PySide6.QtWebSockets", "PySide6.QtRemoteObjects", "PySide6.QtScxml",
    "PySide6.QtStateMachine", "PySide6.QtTextToSpeech", "PySide6.QtSpatialAudio",
    # pylon's Data Processing add-on (vTools): rotvis uses pylon's cameras only
    "pypylon.pylondataprocessing",
]


def _package_folder(name: str) -> Path | None:
    """Where an installed package is (None when it is not installed)."""
    spec = importlib.util.find_spec(name)
    return Path(spec.origin).parent if spec is not None and spec.origin else None


# pypylon (the basler extra), when it is installed, is carried as its wheel lays it out,
# in _internal/pypylon/ and only there. pylon looks for its transport layers
# (libpylon_TL_usb, _gige, _camemu, _gtc) beside the libpylonbase it runs from, and
# PyInstaller's binary dependency analysis would also put a link to each of pylon's
# libraries in the top folder, on the library search path: the libpylonbase loaded
# through that link looks for them there, finds none ("globbing failed") and no camera.
# Those top-level entries are left out (pylon's modules and libraries find each other
# through their RUNPATH, $ORIGIN), and so is pylon's Data Processing add-on (its
# libraries, plugin folders and module: some 185 MiB that rotvis does not use) with the
# README's images. The genicam extra's package carries its libraries beside its modules
# the same way, and the producer of emulated devices it ships (viky.cti, 1 MiB) is
# added (a binary: the datas stay a plain list): the smoke test lists its devices.
PYLON = _package_folder("pypylon")
PYLON_FILES = {p.name for p in PYLON.iterdir() if p.is_file()} if PYLON else set()
GENICAM = _package_folder("genicam")
GENICAM_PRODUCER = ([(str(GENICAM / "viky.cti"), "genicam")]
                    if GENICAM and (GENICAM / "viky.cti").is_file() else [])


def _pylon_unused(parts: tuple[str, ...]) -> bool:
    """Whether a file of the pypylon package is one rotvis does not need: the Data
    Processing add-on's and the README's images."""
    return len(parts) > 1 and (parts[1] == "docs" or
                               any("dataprocessing" in part.lower() for part in parts))


def _pylon_duplicate(dest: str) -> bool:
    """Whether a collected file is a top-level copy of (or link to) one of pylon's."""
    return len(Path(dest).parts) == 1 and Path(dest).name in PYLON_FILES


# The Qt plugins that stay are the desktop's (xcb, Wayland; windows on Windows), offscreen
# and minimal, the image formats rotvis's icons and screenshots use, the input methods
# and the desktop portal's theme. Left out: embedded displays (eglfs, linuxfb, vnc,
# Vulkan KHR display), evdev and TUIO input, the GTK 3 theme (it would load the system's
# GTK against the bundle's copies of its libraries), and image formats rotvis never
# reads through Qt (images are OpenCV's).
UNUSED_PLUGINS = {
    "platforms": {"libqeglfs", "libqlinuxfb", "libqminimalegl", "libqvnc",
                  "libqvkkhrdisplay", "qdirect2d"},
    "platformthemes": {"libqgtk3"},
    "imageformats": {"libqtiff", "libqwebp", "libqicns", "libqtga", "libqwbmp", "libqpdf",
                     "qtiff", "qwebp", "qicns", "qtga", "qwbmp", "qpdf"},
}
UNUSED_PLUGIN_FOLDERS = {"egldeviceintegrations", "generic"}
# Of Qt's own translations, the one that i18n.install_translators loads (qtbase: the
# standard buttons) in the languages rotvis has.
QT_TRANSLATIONS = {"qtbase_zh_CN.qm"}


def _unused(dest: str) -> bool:
    """Whether a collected file (its path in the bundle) is one rotvis does not need."""
    parts = Path(dest).parts
    if parts[0] == "pypylon":
        return _pylon_unused(parts)
    if "plugins" in parts[:-2]:
        folder = parts[parts.index("plugins") + 1]
        stem = parts[-1].split(".")[0]
        return folder in UNUSED_PLUGIN_FOLDERS or stem in UNUSED_PLUGINS.get(folder, ())
    if parts[0] == "PySide6" and "translations" in parts[:-1]:
        return parts[-1] not in QT_TRANSLATIONS
    return False


def _without_unused(binaries):
    """The binaries less the unused ones and the libraries only those needed (Linux: the
    GTK 3 theme brings GTK's whole stack, the eglfs plugins the KMS and GBM libraries)."""
    dropped = [entry for entry in binaries if _unused(entry[0])]
    kept = [entry for entry in binaries if not _unused(entry[0])]
    if WINDOWS or not dropped:
        return kept
    from PyInstaller.depend.bindepend import get_imports

    def needs(entry):
        try:
            return {Path(name).name for name, _path in get_imports(entry[1])}
        except Exception:  # not an ELF file: needs nothing
            return set()

    by_name = {}
    for entry in kept:
        by_name.setdefault(Path(entry[0]).name, []).append(entry)

    def closure(entries):
        seen, queue = set(), list(entries)
        while queue:
            for name in needs(queue.pop()):
                if name not in seen:
                    seen.add(name)
                    queue.extend(by_name.get(name, []))
        return seen

    only_theirs = closure(dropped)  # what the dropped ones need, directly or not
    roots = [entry for entry in kept if Path(entry[0]).name not in only_theirs]
    needed = closure(roots)
    pruned = [entry for entry in kept
              if Path(entry[0]).name not in only_theirs or Path(entry[0]).name in needed]
    gone = sorted({Path(entry[0]).name for entry in binaries} -
                  {Path(entry[0]).name for entry in pruned})
    print(f"rotvis.spec: left out {len(gone)} unused binaries: {' '.join(gone)}")
    return pruned


a = Analysis(
    [str(ROOT / "installer" / "rotvis_main.py")],
    pathex=[str(ROOT)],
    datas=[
        (str(ROOT / "resources" / "translations" / "rotvis_zh_CN.qm"),
         "resources/translations"),
        (str(ROOT / "resources" / "icons" / "rotvis.svg"), "resources/icons"),
        (str(ROOT / "resources" / "icons" / "rotvis.png"), "resources/icons"),
        # the Chinese font for machines without one (app/gui/fonts.py), with its licence
        (str(ROOT / "resources" / "fonts" / "NotoSansCJKsc-Regular-Subset.otf"),
         "resources/fonts"),
        (str(ROOT / "resources" / "fonts" / "OFL.txt"), "resources/fonts"),
    ],
    binaries=GENICAM_PRODUCER,
    # the pools' workers import these by name (pickled functions), not through __main__
    hiddenimports=["core.detection.images", "core.twin.scenarios"],
    excludes=EXCLUDES,
    noarchive=False,
)
a.binaries = _without_unused(a.binaries)
a.datas = [entry for entry in a.datas if not _unused(entry[0])]
if PYLON:
    duplicates = sorted({entry[0] for entry in a.binaries + a.datas
                         if _pylon_duplicate(entry[0])})
    a.binaries = [entry for entry in a.binaries if not _pylon_duplicate(entry[0])]
    a.datas = [entry for entry in a.datas if not _pylon_duplicate(entry[0])]
    print(f"rotvis.spec: pypylon in pypylon/ only: left out {len(duplicates)} top-level "
          f"copies of its libraries: {' '.join(duplicates)}")

pyz = PYZ(a.pure)

programs = [EXE(
    pyz, a.scripts, [],
    exclude_binaries=True,
    name="rotvis",
    console=True,
    icon=ICON,
    upx=False,
)]
if WINDOWS:  # the Start menu's: no console window
    programs.append(EXE(
        pyz, a.scripts, [],
        exclude_binaries=True,
        name="rotvis-gui",
        console=False,
        icon=ICON,
        upx=False,
    ))

coll = COLLECT(
    *programs,
    a.binaries,
    a.datas,
    upx=False,
    name="rotvis",
)
