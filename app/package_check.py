"""The start-up check that rotvis runs on its own `core` and `devices`, not another project's.

`app`, `core` and `devices` are generic names: another project's `core` (or a folder named
so in the working folder, or on PYTHONPATH) comes ahead of rotvis's on the import path and
is imported in its place, and rotvis then fails far from the cause, with a traceback. This
module imports nothing but the standard library's import machinery, so that the check stays
cheap and can run (from app/__init__.py) before anything else of rotvis is imported.
"""

from __future__ import annotations

import importlib.util
import os
import sys

OWN_PACKAGES = ("core", "devices")  # `app` is the package this module is in


def check_packages() -> None:
    """Stop rotvis (exit status 1, one line on standard error) if its `core` or `devices`
    would not be the ones installed beside its `app` (the same folder, links resolved):
    another package of that name found ahead on the import path, or one imported already
    (in sys.modules) from elsewhere. Silent when all is well.

    Skipped in a frozen application (the PyInstaller bundle, installer/rotvis.spec): its
    bootloader ignores PYTHONPATH and its import path holds only the bundle's own folder and
    archive, so nothing foreign can come first; and modules loaded from the archive have
    no file on disk to compare.
    """
    if getattr(sys, "frozen", False):
        return
    home = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
    for name in OWN_PACKAGES:
        expected = os.path.join(home, name)
        found = _location(name)
        if found == expected:
            continue
        if found is None:
            sys.exit(f"rotvis: error: the package '{name}' is missing (expected {expected}): "
                     "install rotvis again")
        sys.exit(f"rotvis: error: the package '{name}' imported from {found} is not "
                 f"rotvis's (expected {expected}); another project's '{name}' shadows it: "
                 "remove it from PYTHONPATH or the working folder")


def _location(name: str) -> str | None:
    """Where the top-level module `name` was imported from (sys.modules), or else would be
    (without importing it): a package's folder, a module's file (links resolved), another
    origin as the import system names it, or None if it is nowhere."""
    try:
        spec = importlib.util.find_spec(name)
    except ValueError:  # in sys.modules without a spec: put there by hand, not imported
        return "an unknown place"
    if spec is None:
        return None
    if spec.submodule_search_locations:  # a package (regular, or a namespace's first part)
        return os.path.realpath(next(iter(spec.submodule_search_locations)))
    return os.path.realpath(spec.origin) if spec.has_location else spec.origin
