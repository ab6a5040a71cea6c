"""rotvis's generic package names (`app`, `core`, `devices`) guarded: the wheel holds only
them, and rotvis refuses, in one line, to start on another project's `core` or `devices`."""

from __future__ import annotations

import importlib.metadata
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import app

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("app", "core", "devices")
# Where the installed rotvis's packages are (the checkout itself, for an editable install).
HOME = Path(app.__file__).resolve().parents[1]
# What the copy of the checkout leaves out: the build's own output and the tools' caches.
NOT_SOURCES = shutil.ignore_patterns(".git", ".venv", "build", "dist", "*.egg-info",
                                     "__pycache__", ".*cache")


def _offline_build_options() -> tuple[list[str], dict[str, str]]:
    """pip wheel's options and environment to build rotvis's wheel without the network.

    With a setuptools in this environment that reads pyproject.toml's SPDX `license`
    (77 and later), no build isolation. Otherwise pip installs setuptools into an isolated
    build environment: from the package indexes and find-links folders configured for pip
    that lie on this machine (local mirrors) only, with pip's configuration files and
    PIP_* variables set aside so that no other index is looked at.
    """
    try:
        if int(importlib.metadata.version("setuptools").split(".")[0]) >= 77:
            return ["--no-build-isolation"], dict(os.environ)
    except importlib.metadata.PackageNotFoundError:
        pass
    listed = subprocess.run([sys.executable, "-m", "pip", "config", "list"],
                            capture_output=True, text=True, check=True).stdout
    found: dict[str, list[str]] = {"index-url": [], "extra-index-url": [], "find-links": []}
    for key, value in re.findall(r"^\S*?\.([a-z-]+)='(.*)'$", listed, re.MULTILINE):
        if key in found:
            found[key] += [v for v in value.split() if not v.startswith(("http:", "https:"))]
    indexes = list(dict.fromkeys(found["index-url"] + found["extra-index-url"]))
    links = list(dict.fromkeys(found["find-links"]))  # the same may come twice (file, env)
    if not indexes and not links:
        pytest.skip("no setuptools>=77 here and no local package index to build offline")
    options = [f"--index-url={indexes[0]}"] if indexes else ["--no-index"]
    options += [f"--extra-index-url={url}" for url in indexes[1:]]
    options += [f"--find-links={place}" for place in links]
    env = {k: v for k, v in os.environ.items() if not k.startswith("PIP_")}
    env["PIP_CONFIG_FILE"] = os.devnull
    return options, env


@pytest.fixture(scope="module")
def wheel_files(tmp_path_factory) -> list[str]:
    """The names of the files in the wheel built from (a copy of) the checkout.

    A copy, so that the build neither writes into the checkout (build/, rotvis.egg-info/)
    nor packs files left in build/lib by an earlier build.
    """
    work = tmp_path_factory.mktemp("wheel")
    source = work / "source"
    shutil.copytree(ROOT, source, ignore=NOT_SOURCES)
    options, env = _offline_build_options()
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", str(source), "--no-deps",
                            "--wheel-dir", str(work / "out"), *options],
                           capture_output=True, text=True, env=env, timeout=300)
    assert built.returncode == 0, built.stdout + built.stderr
    (wheel,) = (work / "out").glob("rotvis-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        return archive.namelist()


def test_the_wheel_holds_only_rotvis_packages(wheel_files):
    tops = {name.split("/")[0] for name in wheel_files}
    info = {top for top in tops if re.fullmatch(r"rotvis-[^/]+\.dist-info", top)}
    assert len(info) == 1
    assert tops - info == set(PACKAGES)


def test_the_wheel_holds_every_package_and_subpackage(wheel_files):
    in_wheel = {name for name in wheel_files if name.endswith("/__init__.py")}
    in_checkout = {path.relative_to(ROOT).as_posix()
                   for top in PACKAGES for path in (ROOT / top).rglob("__init__.py")}
    assert in_checkout - in_wheel == set()


@pytest.fixture
def elsewhere(tmp_path) -> Path:
    """A folder holding another project's `core` (an `__init__.py` only)."""
    folder = tmp_path / "elsewhere"
    (folder / "core").mkdir(parents=True)
    (folder / "core" / "__init__.py").write_text("")
    return folder


def _run(command: list[str], cwd: Path, pythonpath: Path | None = None):
    """Run `command` in `cwd`, with `pythonpath` (alone) as PYTHONPATH."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=120)


def _console_script() -> str:
    """The `rotvis` console script of this environment (beside its Python)."""
    found = shutil.which("rotvis", path=os.path.dirname(sys.executable))
    assert found, f"no rotvis console script beside {sys.executable}"
    return found


def _assert_refused(run, package: Path) -> None:
    """`run` stopped with exit status 1 and one line naming the foreign `package`."""
    name = package.name
    assert run.returncode == 1, run.stdout + run.stderr
    assert run.stdout == ""
    assert run.stderr.splitlines() == [
        f"rotvis: error: the package '{name}' imported from {package.resolve()} is not "
        f"rotvis's (expected {HOME / name}); another project's '{name}' shadows it: "
        "remove it from PYTHONPATH or the working folder"]


@pytest.mark.parametrize("where", ["pythonpath", "working folder"])
def test_python_m_app_refuses_another_core(elsewhere, where):
    if where == "pythonpath":
        run = _run([sys.executable, "-m", "app", "--version"], elsewhere.parent, elsewhere)
    else:
        run = _run([sys.executable, "-m", "app", "--version"], elsewhere)
    _assert_refused(run, elsewhere / "core")


def test_the_console_script_refuses_another_core(elsewhere):
    _assert_refused(_run([_console_script(), "--version"], elsewhere.parent, elsewhere),
                    elsewhere / "core")


def test_another_core_imported_already_is_refused(elsewhere):
    code = (f"import sys; sys.path.insert(0, {str(elsewhere)!r}); import core; "
            "del sys.path[0]; import app")
    _assert_refused(_run([sys.executable, "-c", code], elsewhere.parent), elsewhere / "core")


def test_a_frozen_application_skips_the_check(elsewhere):
    # in the bundle, modules have no files to compare (and nothing foreign comes first)
    run = _run([sys.executable, "-c", "import sys; sys.frozen = True; import app"],
               elsewhere.parent, elsewhere)
    assert (run.returncode, run.stdout, run.stderr) == (0, "", "")


@pytest.mark.parametrize("cwd", ["checkout", "elsewhere"])
@pytest.mark.parametrize("program", ["python -m app", "rotvis"])
def test_rotvis_starts_on_its_own_packages(tmp_path, program, cwd):
    command = [sys.executable, "-m", "app"] if program != "rotvis" else [_console_script()]
    run = _run([*command, "--version"], ROOT if cwd == "checkout" else tmp_path)
    assert (run.returncode, run.stderr) == (0, "")
    assert run.stdout.startswith("rotvis ")
