"""Smoke test of the built bundle (installer/build.py runs it; by hand:
`python installer/smoke_test.py build/installer/rotvis`).

Copies the bundle to a temporary folder outside the repository and runs its `rotvis` from
there with an empty environment (on Linux `PATH=/usr/bin:/bin` and a temporary HOME,
nothing else: no PYTHONPATH, no virtual environment, a temporary working directory), as
on a lab machine that has no Python of the project:

- `rotvis --version` and `rotvis simulate --list`;
- `rotvis simulate offset` and `rotvis batch` on it (the true intrinsics lent with
  --calib): the distance to the pan axis near its truth;
- `rotvis simulate intrinsics` and `rotvis batch` on it: fx near its truth;
- `rotvis gui --sim --screenshot DIR` (under Xvfb on Linux), in English and in Chinese:
  a PNG per window, not blank, the Chinese ones different and no translation missing;
- on Linux, install.sh into the temporary HOME: the link on the PATH runs, the menu
  entry points into the bundle (and passes desktop-file-validate where it is installed);
- where the bundle carries pypylon (built with the basler extra), `rotvis device cameras`
  with PYLON_CAMEMU=2 (pylon's emulator) and nothing else of the environment: both
  emulated cameras listed, then `rotvis acquire` of a one-shot sequence with one of them
  on the `sim` turntable: one frame, from the camera (its frame counter); where it
  carries the genicam extra's viky.cti, its emulated devices listed through
  GENICAM_GENTL64_PATH. Skipped, saying why, in a bundle built without pypylon.

The pools of simulate and batch run with two workers, each with a start method of its
own (on Linux fork, the command line's; forkserver, the desktop application's; spawn,
Windows'), through ROTVIS_POOL_START_METHOD (installer/rotvis_main.py): a worker that
could not start inside the bundle breaks the pool and fails the command.

Only the standard library: any Python 3.11 runs it. Exit status 0 when every check passed.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

WINDOWS = sys.platform == "win32"
EXE = ".exe" if WINDOWS else ""
TIMEOUT_S = 900
SCREENSHOTS = ("main_window", "intrinsics_wizard", "axes_wizard", "offset_wizard",
               "localize_wizard")


class Failed(Exception):
    pass


class Bundle:
    """The bundle's programs, run with an empty environment from a scratch folder."""

    def __init__(self, folder: Path, scratch: Path):
        self.folder = folder
        self.scratch = scratch
        self.home = scratch / "home"
        self.home.mkdir()
        self.cwd = scratch / "cwd"
        self.cwd.mkdir()

    def environment(self, **extra: str) -> dict[str, str]:
        if WINDOWS:
            system = os.environ.get("SYSTEMROOT", r"C:\Windows")  # case-blind there
            env = {"SystemRoot": system, "WINDIR": system,
                   "PATH": rf"{system}\System32;{system}",
                   "USERPROFILE": str(self.home), "HOME": str(self.home),
                   "APPDATA": str(self.home / "AppData" / "Roaming"),
                   "LOCALAPPDATA": str(self.home / "AppData" / "Local"),
                   "TEMP": str(self.scratch), "TMP": str(self.scratch)}
        else:
            env = {"PATH": "/usr/bin:/bin", "HOME": str(self.home)}
        env.update(extra)
        return env

    def run(self, args: list[str], program: str = "rotvis", display: bool = False,
            env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
        command = [str(self.folder / f"{program}{EXE}"), *args]
        if display and not WINDOWS:
            if not shutil.which("xvfb-run"):
                raise Failed("xvfb-run is not installed (Debian: apt-get install xvfb xauth)")
            command = ["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", *command]
        done = subprocess.run(command, cwd=self.cwd, env=env or self.environment(),
                              capture_output=True, text=True, encoding="utf-8",
                              errors="replace", timeout=TIMEOUT_S, check=False)
        if done.returncode != 0:
            raise Failed(f"{' '.join(command)} exited with {done.returncode}:\n"
                         f"{_tail(done.stdout)}{_tail(done.stderr)}")
        return done


def _tail(text: str, lines: int = 25) -> str:
    kept = text.strip().splitlines()[-lines:]
    return "".join(f"    | {line}\n" for line in kept)


def _pool(method: str) -> dict[str, str]:
    """ROTVIS_POOL_START_METHOD, where the platform has that method (Windows: spawn only)."""
    if WINDOWS or method == "fork":
        return {}
    return {"ROTVIS_POOL_START_METHOD": method}


def _true_value(truth: Path, pattern: str) -> float:
    match = re.search(pattern, truth.read_text(encoding="utf-8"), re.MULTILINE | re.DOTALL)
    if not match:
        raise Failed(f"{truth}: no {pattern!r}")
    return float(match.group(1))


def check_png(path: Path, distinct: int = 16) -> str:
    """A PNG of a window: at least 200 x 150 px and not one colour (at least `distinct`
    byte values among those sampled)."""
    if not path.is_file():
        raise Failed(f"{path.name} was not written")
    data = path.read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        raise Failed(f"{path.name} is not a PNG")
    width, height = struct.unpack(">II", data[16:24])
    chunks, k = [], 8
    while k < len(data):
        length, kind = struct.unpack(">I4s", data[k:k + 8])
        if kind == b"IDAT":
            chunks.append(data[k + 8:k + 8 + length])
        k += 12 + length
    pixels = zlib.decompress(b"".join(chunks))
    if width < 200 or height < 150 or len(set(pixels[::97])) < distinct:
        raise Failed(f"{path.name}: {width} x {height} px, {len(set(pixels[::97]))} "
                     "distinct byte values: blank or too small")
    return f"{width}x{height}"


def check_version(b: Bundle) -> str:
    out = b.run(["--version"]).stdout.strip()
    if not re.fullmatch(r"rotvis \S+", out):
        raise Failed(f"rotvis --version printed {out!r}")
    listed = b.run(["simulate", "--list"]).stdout
    if "offset" not in listed or "intrinsics" not in listed:
        raise Failed(f"rotvis simulate --list: no offset or intrinsics scenario in\n{listed}")
    return out


def check_offset(b: Bundle) -> str:
    folder = b.scratch / "offset"
    b.run(["simulate", "offset", "-o", str(folder), "--workers", "2"],
          env=b.environment(**_pool("fork")))
    images = len(list((folder / "img").glob("*.png")))
    result = json.loads(b.run(
        ["batch", str(folder / "imageset.yaml"), "-o", str(b.scratch / "calibration.yaml"),
         "--calib", str(folder / "truth.yaml"), "--workers", "2", "--json"],
        env=b.environment(**_pool("forkserver"))).stdout)
    distance = result["offset"]["distance_mm"]
    true = _true_value(folder / "truth.yaml",
                       r"^offset:\n(?:\s+camera: \w+\n)?\s+distance_mm: ([-\d.e]+)")
    if abs(distance - true) > 0.5:
        raise Failed(f"offset: {distance:.3f} mm against the truth's {true:.3f} mm")
    return (f"{images} images; offset {distance:.3f} mm (true {true:.3f}); pools: fork, "
            f"{'spawn' if WINDOWS else 'forkserver'}")


def check_intrinsics(b: Bundle) -> str:
    folder = b.scratch / "intrinsics"
    spawn = b.environment(**_pool("spawn"))
    b.run(["simulate", "intrinsics", "-o", str(folder), "--workers", "2"], env=spawn)
    result = json.loads(b.run(
        ["batch", str(folder), "-o", str(folder / "calibration.yaml"), "--workers", "2",
         "--json"], env=spawn).stdout)
    fx = result["cameras"]["main"]["camera_matrix"][0][0]
    true = _true_value(folder / "truth.yaml", r"camera_matrix:\n\s*- \[([-\d.e]+),")
    if abs(fx / true - 1) > 1e-3:
        raise Failed(f"intrinsics: fx {fx:.2f} against the truth's {true:.2f}")
    rms = result["cameras"]["main"]["rms_px"]
    return f"fx {fx:.2f} (true {true:.2f}), RMS {rms:.3f} px; pools: spawn"


def check_gui(b: Bundle) -> str:
    shots = {}
    for language in ("en", "zh_CN"):
        folder = b.scratch / f"shots-{language}"
        done = b.run(["gui", "--sim", "--screenshot", str(folder), "--language", language],
                     display=True)
        if "no translation" in done.stderr:
            raise Failed(f"rotvis gui --language {language}:\n{_tail(done.stderr)}")
        sizes = [check_png(folder / f"{name}.png") for name in SCREENSHOTS]
        shots[language] = folder
    same = [name for name in SCREENSHOTS
            if (shots["en"] / f"{name}.png").read_bytes()
            == (shots["zh_CN"] / f"{name}.png").read_bytes()]
    if same:
        raise Failed(f"the Chinese screenshots of {', '.join(same)} are the English ones")
    if WINDOWS:  # the windowed program, as the Start menu runs it
        b.run(["--sim", "--screenshot", str(b.scratch / "shots-gui")], program="rotvis-gui")
        check_png(b.scratch / "shots-gui" / "main_window.png")
    return (f"{len(SCREENSHOTS)} PNGs in English and in Chinese (main window {sizes[0]}), "
            "Qt's and rotvis's Chinese translations loaded")


def check_install(b: Bundle) -> str:
    if WINDOWS:
        return "skipped (Linux only)"
    subprocess.run(["sh", str(b.folder / "install.sh")], env=b.environment(), check=True,
                   capture_output=True, timeout=60)
    link = b.home / ".local" / "bin" / "rotvis"
    entry = b.home / ".local" / "share" / "applications" / "rotvis.desktop"
    icon = b.home / ".local" / "share" / "icons" / "hicolor" / "256x256" / "apps" / "rotvis.png"
    out = subprocess.run([str(link), "--version"], env=b.environment(), capture_output=True,
                         text=True, check=True, timeout=120).stdout.strip()
    exec_line = next(line for line in entry.read_text().splitlines()
                     if line.startswith("Exec="))
    if str(b.folder / "rotvis") not in exec_line or not icon.is_file():
        raise Failed(f"install.sh: {exec_line!r}, icon {icon} {icon.is_file()}")
    validated = ""
    if shutil.which("desktop-file-validate"):
        check = subprocess.run(["desktop-file-validate", str(entry)], capture_output=True,
                               text=True, check=False)
        if check.returncode != 0 or "error" in check.stdout.lower():
            raise Failed(f"desktop-file-validate: {check.stdout}{check.stderr}")
        validated = ", valid (desktop-file-validate)"
    return f"~/.local/bin/rotvis runs ({out}); {exec_line}{validated}"


PYLON_SERIALS = ("0815-0000", "0815-0001")  # PYLON_CAMEMU=2: the emulator's cameras


def _cameras(b: Bundle, **extra: str) -> list[dict]:
    done = b.run(["device", "cameras", "--json"], env=b.environment(**extra))
    return json.loads(done.stdout)["cameras"]


def check_cameras(b: Bundle) -> str:
    internal = b.folder / "_internal"
    if not (internal / "pypylon").is_dir():
        return ("skipped: the bundle carries no pypylon (built without the basler extra: "
                "pip install -e '.[basler]' before make installer)")
    found = _cameras(b, PYLON_CAMEMU=str(len(PYLON_SERIALS)))
    emulated = [c["serial"] for c in found
                if c["backend"] == "pylon" and c.get("device_class") == "BaslerCamEmu"]
    if sorted(emulated) != list(PYLON_SERIALS):
        raise Failed(f"rotvis device cameras with PYLON_CAMEMU=2 listed {found}, not the "
                     f"emulated {', '.join(PYLON_SERIALS)}")
    # one frame from the second emulated camera, on the simulated turntable (JSON is YAML)
    sequence = b.scratch / "sequence.yaml"
    sequence.write_text(json.dumps({
        "rotvis_sequence": 1, "settle_s": 0.0,
        "turntable": {"driver": "sim", "port": "", "axes": {"pan": "pan", "tilt": "tilt"}},
        "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
        "cameras": {"main": {"backend": "pylon", "serial": PYLON_SERIALS[1],
                             "pixel_format": "Mono8", "trigger": "software"}},
        "shots": [{"role": "offset", "target": "wall", "cameras": ["main"], "pan_deg": 0}],
    }), encoding="utf-8")
    folder = b.scratch / "acquired"
    result = json.loads(b.run(["acquire", str(sequence), "-o", str(folder), "--json", "-q"],
                              env=b.environment(PYLON_CAMEMU="2")).stdout)
    manifest = (folder / "imageset.yaml").read_text(encoding="utf-8")
    counter = re.search(r"frame_counter: (\d+)", manifest)
    if result["frames"] != 1 or not counter:
        raise Failed(f"rotvis acquire: {result['frames']} frames, frame counter "
                     f"{counter and counter.group(1)}:\n{manifest}")
    # the emulator's test pattern, a diagonal ramp: its filtered rows take few byte values
    size = check_png(folder / "img" / "offset_main_0000.png", distinct=4)
    said = (f"pylon: {', '.join(emulated)} listed (BaslerCamEmu); rotvis acquire: one "
            f"{size} frame from {PYLON_SERIALS[1]} (frame counter {counter.group(1)})")
    viky = internal / "genicam" / "viky.cti"
    if viky.is_file():
        devices = [c for c in _cameras(b, GENICAM_GENTL64_PATH=str(viky.parent))
                   if c["backend"] == "genicam"]
        if not devices:
            raise Failed(f"rotvis device cameras: no device of the bundle's {viky.name}")
        said += f"; genicam: {len(devices)} devices of the bundle's viky.cti"
    return said


def size_mib(folder: Path) -> float:
    return sum(p.lstat().st_size for p in folder.rglob("*")
               if p.is_symlink() or p.is_file()) / 2**20


def main() -> int:
    parser = argparse.ArgumentParser(description="Smoke test of the rotvis bundle")
    parser.add_argument("bundle", type=Path, help="the bundle's folder (build/installer/rotvis)")
    parser.add_argument("--in-place", action="store_true", help="run it where it is, "
                        "not from a copy in a temporary folder")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = parser.parse_args()
    source = args.bundle.resolve()
    if not (source / f"rotvis{EXE}").is_file():
        print(f"smoke test: no rotvis{EXE} in {source}", file=sys.stderr)
        return 2

    scratch = Path(tempfile.mkdtemp(prefix="rotvis-smoke-"))
    failures = 0
    try:
        folder = source
        if not args.in_place:
            folder = scratch / "elsewhere" / "rotvis"
            shutil.copytree(source, folder, symlinks=True)
        bundle = Bundle(folder, scratch)
        print(f"smoke test: {folder} ({size_mib(folder):.0f} MiB), environment "
              f"{' '.join(f'{k}={v}' for k, v in bundle.environment().items())}, "
              f"working directory {bundle.cwd}", flush=True)
        for name, check in (("version", check_version), ("offset", check_offset),
                            ("intrinsics", check_intrinsics), ("gui", check_gui),
                            ("install", check_install), ("cameras", check_cameras)):
            started = time.monotonic()
            try:
                said = check(bundle)
                status = "ok"
            except (Failed, subprocess.SubprocessError, OSError, KeyError, ValueError) as exc:
                said, status = str(exc), "FAILED"
                failures += 1
            print(f"  {status:6} {name:10} {time.monotonic() - started:6.1f} s  {said}",
                  flush=True)
    finally:
        if args.keep:
            print(f"smoke test: kept {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    checks = 6
    print(f"smoke test: {checks - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
