"""The Chinese font rotvis ships, for machines that have none of their own.

A Linux desktop without a CJK font (DejaVu and Liberation only, say) draws every Chinese
character as a box. rotvis carries a subset of Noto Sans CJK SC (resources/fonts/, its
README says how it is made) and, once the QApplication exists and before any window is
built:

    register_chinese_font()

When the system has a font for Simplified Chinese that renders the application font's
Chinese, nothing changes. Otherwise the shipped font is added to the application and put
after the application font's own family: Latin text keeps its font, and each Chinese
character the system font lacks comes from the shipped one. On fontconfig (Linux) the
added font also joins the fallbacks of every other font the application uses.
"""

from __future__ import annotations

import logging
from pathlib import Path

from app.gui.i18n import resources_dir
from app.gui.qt import QtGui

LOG = logging.getLogger("rotvis")

FONT_FILE = "NotoSansCJKsc-Regular-Subset.otf"
FAMILY = "Noto Sans CJK SC Subset"  # its own name: never taken for a system's full font
# Chinese the system's fonts must render to be enough: the language's own name, glossary
# words and full-width punctuation
CHINESE_SAMPLE = "简体中文：标定转台（方位、俯仰）的光心偏距。"


def shipped_font_path() -> Path:
    """The shipped font file, in the resources folder of the checkout or of the bundle."""
    return resources_dir() / "fonts" / FONT_FILE


def renders(font: QtGui.QFont, text: str) -> bool:
    """Whether `font`, with the fallbacks Qt would take for it, has a glyph for every
    character of `text` that is not white space."""
    metrics = QtGui.QFontMetrics(font)
    return all(metrics.inFontUcs4(ord(char)) for char in text if not char.isspace())


def system_has_chinese(font: QtGui.QFont) -> bool:
    """Whether the system has a font for Simplified Chinese and `font` (its fallbacks
    included) renders CHINESE_SAMPLE."""
    chinese = QtGui.QFontDatabase.families(QtGui.QFontDatabase.WritingSystem.SimplifiedChinese)
    return bool(chinese) and renders(font, CHINESE_SAMPLE)


def register_chinese_font(app: QtGui.QGuiApplication | None = None) -> str | None:
    """Make the shipped font the Chinese fallback of `app` (default: the running
    application) where the system has no Chinese of its own; return the family put in
    place (FAMILY), or None where it was not needed or could not be loaded (a warning in
    the log: Chinese then shows as the system can). Calling it again changes nothing."""
    app = app or QtGui.QGuiApplication.instance()
    if app is None:
        raise RuntimeError("register_chinese_font needs a QApplication first")
    font = app.font()
    if FAMILY in font.families():
        return FAMILY
    if system_has_chinese(font):
        return None
    path = shipped_font_path()
    font_id = QtGui.QFontDatabase.addApplicationFont(str(path))
    if font_id < 0:
        LOG.warning("the Chinese font %s could not be loaded: Chinese text may show as "
                    "boxes", path)
        return None
    (family,) = QtGui.QFontDatabase.applicationFontFamilies(font_id)
    # the family the system resolved the application font to, not its alias ("Sans
    # Serif"): an alias first in the list would let the shipped font draw Latin too
    font.setFamilies([QtGui.QFontInfo(font).family(), family])
    app.setFont(font)
    return family
