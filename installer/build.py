"""Build the rotvis bundle (make installer): PyInstaller with installer/rotvis.spec, then
the bundle's smoke test (installer/smoke_test.py). The same on Linux and on Windows:

    .venv/bin/python installer/build.py            # Linux (make installer does this)
    .venv\\Scripts\\python installer\\build.py       # Windows, in the project's venv

Writes build/installer/rotvis/ (the folder to hand out: `rotvis`, on Windows also
`rotvis-gui.exe`, with everything they need under `_internal/`), beside it the archive of
that folder (rotvis-VERSION-linux-x86_64.tar.gz, or -windows-AMD64.zip), and PyInstaller's
intermediate files in build/installer/work/. Prints the bundle's size and what the smoke
test did; the exit status is the smoke test's (or PyInstaller's, when that fails).
"""

from __future__ import annotations

import argparse
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HERE = ROOT / "installer"
OUT = ROOT / "build" / "installer"
BUNDLE = OUT / "rotvis"
WINDOWS = sys.platform == "win32"


def version() -> str:
    text = (ROOT / "core" / "__init__.py").read_text(encoding="utf-8")
    return re.search(r'^__version__ = "([^"]+)"', text, re.MULTILINE).group(1)


def size_of(folder: Path) -> tuple[int, int]:
    """Bytes and files in a folder, links counted as links (as they are unpacked)."""
    total = files = 0
    for path in folder.rglob("*"):
        if path.is_symlink() or path.is_file():
            total += path.lstat().st_size
            files += 1
    return total, files


def run_pyinstaller() -> None:
    command = [sys.executable, "-m", "PyInstaller", "--noconfirm", "--log-level", "WARN",
               "--distpath", str(OUT), "--workpath", str(OUT / "work"),
               str(HERE / "rotvis.spec")]
    print("build:", " ".join(command), flush=True)
    subprocess.run(command, check=True, cwd=ROOT)


def strip_interpreter() -> None:
    """Linux: the debugging information of the interpreter built here (pyenv's libpython
    is three quarters debugging information). The wheels' libraries are left as they
    come: they are stripped already, and strip can damage the ones patchelf has edited."""
    strip = shutil.which("strip")
    if WINDOWS or not strip:
        return
    internal = BUNDLE / "_internal"
    targets = [p for p in internal.glob("libpython3*.so*") if not p.is_symlink()]
    targets += [p for p in internal.glob("python3*/lib-dynload/*.so") if not p.is_symlink()]
    if targets:
        subprocess.run([strip, "--strip-debug", *map(str, targets)], check=True)


# The licence notices of the camera extras the bundle carries, as their wheels ship them:
# {package in _internal/: [(distribution, where its notices are: in its dist-info, or a
# folder of the package)]}.
NOTICES = {
    "pypylon": [("pypylon", "dist-info")],
    "genicam": [("genicam", "dist-info"), ("genicam", "genicam/licenses")],
    "harvesters": [("harvesters", "dist-info")],
}
NOTICES_README = """\
The licence notices of the camera libraries this bundle carries, as their packages ship
them, one folder each:

- pypylon/: Basler's pypylon (BSD-3-Clause). pypylon carries the pylon runtime (pylon's
  libraries and transport layers, and Basler's builds of GenICam's GenApi, log4cpp and
  libusb), but its package ships only its own licence: the notices of the pylon runtime,
  GenICam, log4cpp and libusb are not in it (Basler's pylon Software Suite has them).
- genicam/: the EMVA's genicam package: GenICam's licence (LICENSE.txt,
  GenICam_License.pdf), the notices of what its libraries contain, and the viky
  producer's licence.
- harvesters/: harvesters (Apache License 2.0).
"""


def _notice_files(distribution: str, where: str) -> list[Path]:
    from importlib import metadata

    try:
        dist = metadata.distribution(distribution)
    except metadata.PackageNotFoundError:
        return []
    if where == "dist-info":
        return [Path(dist.locate_file(f)) for f in dist.files or ()
                if ".dist-info/" in f.as_posix() and re.search(
                    r"(LICEN[CS]E|COPYING|NOTICE)", f.name, re.IGNORECASE)]
    folder = Path(dist.locate_file(where))
    return sorted(p for p in folder.iterdir() if p.is_file()) if folder.is_dir() else []


def add_licenses() -> list[str]:
    """licenses/ at the bundle's top: the notices of the camera extras it carries (those
    collected under _internal/). Returns the folders written."""
    target = BUNDLE / "licenses"
    written = []
    for package, sources in NOTICES.items():
        if not (BUNDLE / "_internal" / package).is_dir() and not _in_archive(package):
            continue
        files = [f for source in sources for f in _notice_files(*source)]
        if not files:
            continue
        (target / package).mkdir(parents=True, exist_ok=True)
        for f in files:
            shutil.copy2(f, target / package / f.name)
        written.append(package)
    if written:
        (target / "README.txt").write_text(NOTICES_README, encoding="utf-8")
    return written


def _in_archive(package: str) -> bool:
    """Whether a pure-Python package went into the bundle's module archive (harvesters
    has no folder under _internal/): the archive's table of contents lists it."""
    toc = OUT / "work" / "rotvis" / "PYZ-00.toc"
    return toc.is_file() and f"('{package}'," in toc.read_text(errors="replace")


def add_files() -> None:
    """The bundle's top level: how to install it; on Linux the menu entry and its
    installer; the camera libraries' licence notices."""
    shutil.copy2(HERE / "bundle-readme.txt", BUNDLE / "README.txt")
    carried = add_licenses()
    if carried:
        print(f"build: licenses/: the notices of {', '.join(carried)}")
    if not WINDOWS:
        shutil.copy2(HERE / "rotvis.desktop", BUNDLE / "rotvis.desktop")
        shutil.copy2(HERE / "install.sh", BUNDLE / "install.sh")
        (BUNDLE / "install.sh").chmod(0o755)


def archive() -> Path:
    """The folder as one file to copy to the lab machines (links kept on Linux)."""
    system = "windows" if WINDOWS else platform.system().lower()
    base = OUT / f"rotvis-{version()}-{system}-{platform.machine()}"
    for old in OUT.glob("rotvis-*.tar.gz"):
        old.unlink()
    for old in OUT.glob("rotvis-*.zip"):
        old.unlink()
    return Path(shutil.make_archive(str(base), "zip" if WINDOWS else "gztar",
                                    root_dir=OUT, base_dir="rotvis"))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-smoke-test", action="store_true", help="build only")
    parser.add_argument("--no-archive", action="store_true", help="no .tar.gz / .zip")
    args = parser.parse_args()

    started = time.monotonic()
    if BUNDLE.exists():
        shutil.rmtree(BUNDLE)
    try:
        run_pyinstaller()
    except subprocess.CalledProcessError as exc:
        print(f"build: PyInstaller failed (status {exc.returncode})", file=sys.stderr)
        return 1
    strip_interpreter()
    add_files()
    built = time.monotonic() - started
    size, files = size_of(BUNDLE)
    print(f"build: {BUNDLE.relative_to(ROOT)} in {built:.0f} s: {size / 2**20:.0f} MiB "
          f"in {files} files")
    if not args.no_archive:
        packed = archive()
        print(f"build: {packed.relative_to(ROOT)}: {packed.stat().st_size / 2**20:.0f} MiB")
    if args.no_smoke_test:
        return 0
    return subprocess.call([sys.executable, str(HERE / "smoke_test.py"), str(BUNDLE)])


if __name__ == "__main__":
    sys.exit(main())
