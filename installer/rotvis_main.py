"""The bundle's entry point: `rotvis` (and, on Windows, the windowed `rotvis-gui`).

The same as the `rotvis` console script, with what a frozen application needs first:

- `multiprocessing.freeze_support()` before anything else. The detection and rendering
  pools start their workers (with spawn, on Windows; with a fork server, in the desktop
  application on Linux) by running this executable again with multiprocessing's own
  arguments: those processes do their work here and exit, never reaching the command
  line. (Forked workers, the command line's on Linux, start from the running process.)
- `rotvis-gui` is the same program under another name, without a console: it runs
  `rotvis gui` (and any arguments after). With no console, standard output and error
  are None: they go to the null device, so that progress and warnings have somewhere
  to go (the application shows its own log).
- `ROTVIS_POOL_START_METHOD=spawn|forkserver` (for the smoke test, installer/smoke_test.py)
  has the pools start their workers that way whatever the platform, so that Linux can
  check the start methods the bundle uses on Windows and in the desktop application.
"""

import multiprocessing
import os
import sys


def _main() -> int:
    multiprocessing.freeze_support()  # a pool's worker, fork server or resource tracker
    for name in ("stdout", "stderr"):
        if getattr(sys, name) is None:
            setattr(sys, name, open(os.devnull, "w", encoding="utf-8"))  # noqa: SIM115
    argv = sys.argv[1:]
    program = os.path.splitext(os.path.basename(sys.executable))[0].lower()
    if program == "rotvis-gui" and argv[:1] != ["gui"]:
        argv = ["gui", *argv]
    method = os.environ.get("ROTVIS_POOL_START_METHOD")
    if method:
        _start_pools_with(method)
    from app.cli.main import main

    return main(argv)


def _start_pools_with(method: str) -> None:
    """Replace the pools' choice of start method (core.workers.process_pool_context)."""
    import core.workers

    if method not in multiprocessing.get_all_start_methods():
        sys.exit(f"rotvis: error: ROTVIS_POOL_START_METHOD={method}: this platform has "
                 f"{', '.join(multiprocessing.get_all_start_methods())}")

    def context():
        chosen = multiprocessing.get_context(method)
        if method == "forkserver":
            chosen.set_forkserver_preload(["core.detection.images"])
        return chosen

    core.workers.process_pool_context = context


if __name__ == "__main__":
    sys.exit(_main())
