"""Make the Chinese font rotvis ships (app/gui/fonts.py) from the installed Noto Sans CJK SC.

    apt-get install fonts-noto-cjk
    .venv/bin/pip install -e '.[fonts]'          # fontTools
    .venv/bin/python resources/fonts/subset_font.py [--source FONT]

The subset holds every character of the Chinese translations (rotvis_zh_CN.ts), the
3755 characters of GB2312 level 1 (the common ones, so that most new texts need no new
subset), ASCII and Latin-1, general punctuation, the CJK symbols and punctuation and the
full-width forms. Left out: the glyphs of the other languages' forms (the `locl` feature:
Japanese, Korean, Traditional) and of vertical text, which rotvis never lays out. The
family is renamed (app/gui/fonts.py's FAMILY) so that it is never taken for a system's
full Noto Sans CJK SC. The same source gives the same file, byte for byte.
"""

from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from fontTools import subset
from fontTools.ttLib import TTCollection, TTFont

from app.gui.fonts import FAMILY, shipped_font_path
from app.gui.i18n import translations_dir

# Debian's fonts-noto-cjk: one collection of the Japanese, Korean, Simplified and
# Traditional Chinese faces
UPSTREAM = Path("/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc")
UPSTREAM_FAMILY = "Noto Sans CJK SC"
POSTSCRIPT_NAME = "NotoSansCJKscSubset-Regular"
# ASCII, Latin-1, general punctuation (dashes, quotes, ellipsis), CJK symbols and
# punctuation (、。「」), full-width forms (，：（）)
RANGES = ((0x20, 0x7E), (0xA0, 0xFF), (0x2000, 0x206F), (0x3000, 0x303F), (0xFF00, 0xFFEF))
UNUSED_FEATURES = {"locl", "vert", "vrt2", "vkna", "vkrn", "vpal", "vhal", "valt", "vjmo"}
UNUSED_TABLES = ["vhea", "vmtx", "VORG"]  # vertical metrics


def translated_characters(ts: Path) -> set[str]:
    """Every character of the translations in a Qt .ts file (obsolete ones left out),
    less control characters (line breaks)."""
    text = "".join("".join(translation.itertext())
                   for translation in ET.parse(ts).getroot().iter("translation")
                   if translation.get("type") not in ("obsolete", "vanished"))
    return {char for char in text if char >= " "}


def gb2312_level1() -> set[str]:
    """The 3755 common characters of GB2312 (level 1: bytes 0xB0A1 to 0xD7F9)."""
    return {bytes((row, cell)).decode("gb2312")
            for row in range(0xB0, 0xD8) for cell in range(0xA1, 0xFF)
            if (row, cell) <= (0xD7, 0xF9)}


def characters() -> set[str]:
    """What the subset holds: the translations', GB2312 level 1 and RANGES."""
    ranged = {chr(code) for first, last in RANGES for code in range(first, last + 1)}
    return translated_characters(translations_dir() / "rotvis_zh_CN.ts") | gb2312_level1() | ranged


def open_upstream(source: Path) -> TTFont:
    """The Simplified Chinese face of `source`: a collection (.ttc) or one font."""
    if source.suffix.lower() != ".ttc":
        return TTFont(source, recalcTimestamp=False)
    for index, face in enumerate(TTCollection(source, lazy=True).fonts):
        if face["name"].getDebugName(1) == UPSTREAM_FAMILY:
            return TTFont(source, fontNumber=index, recalcTimestamp=False)
    raise SystemExit(f"{source} has no {UPSTREAM_FAMILY}")


def rename(font: TTFont) -> None:
    """Give the subset its own family and PostScript names, in the name table and in the
    CFF table (which names the collection's first face)."""
    upstream_postscript = font["name"].getDebugName(6)
    for record in font["name"].names:
        if record.nameID in (1, 3, 4, 6, 16):
            text = str(record).replace(upstream_postscript, POSTSCRIPT_NAME)
            record.string = text.replace(UPSTREAM_FAMILY, FAMILY)
    if "CFF " in font:
        cff = font["CFF "].cff
        cff.fontNames = [POSTSCRIPT_NAME]
        top = cff.topDictIndex[0]
        top.FamilyName, top.FullName = FAMILY, f"{FAMILY} Regular"


def make_subset(source: Path, output: Path) -> tuple[int, str]:
    """Write the subset of `source` into `output`; return how many characters it holds
    and the upstream's version. Stops, naming them, if the source lacks characters of
    the translations."""
    font = open_upstream(source)
    version = font["name"].getDebugName(5)
    cmap = font.getBestCmap()
    lacking = sorted(translated_characters(translations_dir() / "rotvis_zh_CN.ts")
                     - {chr(code) for code in cmap})
    if lacking:
        raise SystemExit(f"{source} lacks {''.join(lacking)} of the translations")
    wanted = {ord(char) for char in characters()} & set(cmap)
    options = subset.Options()
    options.name_IDs = ["*"]  # the copyright, the licence and the designers
    options.name_languages = ["*"]
    options.layout_features = [tag for tag in options.layout_features
                               if tag not in UNUSED_FEATURES]
    options.drop_tables += UNUSED_TABLES
    subsetter = subset.Subsetter(options)
    subsetter.populate(unicodes=wanted)
    subsetter.subset(font)
    rename(font)
    font.save(output)
    return len(wanted), version


def main(argv: list[str] | None = None) -> int:
    """Regenerate the shipped font and say what it holds."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=Path, default=UPSTREAM,
                        help=f"the upstream font (default: {UPSTREAM})")
    parser.add_argument("--output", type=Path, default=shipped_font_path(),
                        help="where the subset goes (default: the shipped font)")
    args = parser.parse_args(argv)
    count, version = make_subset(args.source, args.output)
    print(f"{args.output}: {count} characters of {UPSTREAM_FAMILY} ({version}), "
          f"{args.output.stat().st_size / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
