"""Sphinx configuration of rotvis's manual (`make docs`: warnings are errors).

The pages are Markdown (myst-parser); the command reference is generated from the
command line's own parser (sphinx-argparse), which imports no Qt, so the manual builds
without a display and without a network."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from core import __version__  # noqa: E402

project = "rotvis"
author = "the rotvis authors"
copyright = "the rotvis authors, Apache-2.0"  # noqa: A001 - Sphinx's name
version = release = __version__

extensions = ["myst_parser", "sphinxarg.ext"]
source_suffix = {".md": "markdown"}
myst_enable_extensions = ["colon_fence", "deflist"]
myst_heading_anchors = 3

exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "shrink_screenshots.py"]
language = "en"
html_theme = "alabaster"
html_static_path = ["_static"]
html_title = f"rotvis {release}"
html_theme_options = {"page_width": "1100px", "sidebar_width": "240px"}
# the manual is read offline, on the lab machine: nothing fetched from elsewhere
html_show_sourcelink = False
