"""The Chinese font rotvis ships (app/gui/fonts.py, resources/fonts/): it holds every
character of the Chinese translations; on a machine whose only fonts are DejaVu, Qt draws
every translation with real glyphs once it is registered (and boxes without it); on a
machine with a Chinese font, registering changes nothing; the bundle carries it where
the application looks for it."""

from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from app.gui import fonts, i18n
from app.gui.qt import QtGui

ROOT = Path(__file__).resolve().parents[1]
TS = i18n.translations_dir() / "rotvis_zh_CN.ts"
REGENERATE = ("regenerate it (resources/fonts/README.md): apt-get install fonts-noto-cjk; "
              ".venv/bin/pip install -e '.[fonts]'; "
              ".venv/bin/python resources/fonts/subset_font.py")
MAX_BYTES = 2_500_000


def _translations() -> list[str]:
    """The Chinese texts of rotvis_zh_CN.ts (obsolete ones left out)."""
    return ["".join(translation.itertext())
            for translation in ET.parse(TS).getroot().iter("translation")
            if translation.get("type") not in ("obsolete", "vanished")]


def test_the_font_holds_every_character_of_the_translations(qapp):
    raw = QtGui.QRawFont(str(fonts.shipped_font_path()), 12)
    assert raw.isValid(), f"Qt cannot load {fonts.shipped_font_path()}: {REGENERATE}"
    assert raw.familyName() == fonts.FAMILY
    shown = "".join(_translations()) + "".join(i18n.LANGUAGES.values()) + fonts.CHINESE_SAMPLE
    lacking = sorted({char for char in shown
                      if char >= " " and not raw.supportsCharacter(ord(char))})
    assert not lacking, (
        f"the shipped font lacks {''.join(lacking)} "
        f"({' '.join(f'U+{ord(char):04X}' for char in lacking)}) of the Chinese "
        f"translations: {REGENERATE}")


def test_the_font_is_small():
    assert fonts.shipped_font_path().stat().st_size <= MAX_BYTES


# Run with a fonts.conf of DejaVu only: every translation laid out in a QLabel's font, the
# Chinese font registered first or not; prints the characters no font that drew them
# supports, how many glyphs were boxes (glyph 0), and the fonts that draw Latin text.
RENDER = """
import json, sys
from app.gui import fonts
from app.gui.qt import QtGui, QtWidgets

app = QtWidgets.QApplication([])
registered = fonts.register_chinese_font(app) if sys.argv[1] == "register" else None
unsupported, boxes = set(), 0
for text in json.load(sys.stdin):
    label = QtWidgets.QLabel(text)
    layout = QtGui.QTextLayout(text, label.font())
    layout.beginLayout()
    layout.createLine()
    layout.endLayout()
    runs = layout.glyphRuns()
    boxes += sum(list(run.glyphIndexes()).count(0) for run in runs)
    unsupported |= {char for char in text if not char.isspace() and not any(
        run.rawFont().supportsCharacter(ord(char)) for run in runs)}
latin = QtGui.QTextLayout("Calibration", QtWidgets.QLabel().font())
latin.beginLayout()
latin.createLine()
latin.endLayout()
print(json.dumps({"registered": registered, "unsupported": "".join(sorted(unsupported)),
                  "boxes": boxes,
                  "latin": sorted({run.rawFont().familyName() for run in latin.glyphRuns()}),
                  "families": QtGui.QFontDatabase.families()}))
"""


@pytest.fixture(scope="module")
def dejavu_only(tmp_path_factory) -> dict[str, str]:
    """The environment of a machine with DejaVu fonts only: FONTCONFIG_FILE names a
    fonts.conf whose one folder holds copies of the system's DejaVu fonts (the usual
    aliases point to them), HOME and the XDG folders are empty ones."""
    found = sorted(Path("/usr/share/fonts").rglob("DejaVu*.ttf"))
    if not found:
        pytest.skip("no DejaVu fonts in /usr/share/fonts (Debian's fonts-dejavu-core)")
    work = tmp_path_factory.mktemp("dejavu-only")
    folder = work / "fonts"
    folder.mkdir()
    for path in found:
        shutil.copy(path, folder / path.name)
    aliases = "".join(f"  <alias><family>{generic}</family><prefer><family>{family}</family>"
                      "</prefer></alias>\n"
                      for generic, family in (("sans-serif", "DejaVu Sans"),
                                              ("Sans Serif", "DejaVu Sans"),  # Qt's default
                                              ("serif", "DejaVu Serif"),
                                              ("monospace", "DejaVu Sans Mono")))
    conf = work / "fonts.conf"
    conf.write_text('<?xml version="1.0"?>\n'
                    '<!DOCTYPE fontconfig SYSTEM "urn:fontconfig:fonts.dtd">\n'
                    f"<fontconfig>\n  <dir>{folder}</dir>\n"
                    f"  <cachedir>{work / 'cache'}</cachedir>\n{aliases}</fontconfig>\n")
    env = {key: value for key, value in os.environ.items()
           if not key.startswith(("FONTCONFIG", "XDG_", "QT_"))}
    env.update(FONTCONFIG_FILE=str(conf), QT_QPA_PLATFORM="offscreen", HOME=str(work),
               XDG_CONFIG_HOME=str(work / "config"), XDG_DATA_HOME=str(work / "data"),
               XDG_CACHE_HOME=str(work / "cache"))
    return env


def _render(env: dict[str, str], how: str) -> dict:
    """RENDER's findings for every translation, `how` "register" or "as it is"."""
    run = subprocess.run([sys.executable, "-c", RENDER, how], input=json.dumps(_translations()),
                         capture_output=True, text=True, env=env, cwd=ROOT, timeout=120)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.splitlines()[-1])


def test_with_dejavu_only_every_chinese_character_has_a_glyph(dejavu_only):
    seen = _render(dejavu_only, "register")
    assert not any("CJK" in family and family != fonts.FAMILY for family in seen["families"])
    assert seen["registered"] == fonts.FAMILY
    assert (seen["unsupported"], seen["boxes"]) == ("", 0)
    assert seen["latin"] == ["DejaVu Sans"]  # as without it


def test_with_dejavu_only_and_no_registration_chinese_is_boxes(dejavu_only):
    # the check above can fail: without the shipped font, the same texts have no glyphs
    seen = _render(dejavu_only, "as it is")
    assert seen["registered"] is None
    assert "标" in seen["unsupported"] and seen["boxes"] > 100
    assert seen["latin"] == ["DejaVu Sans"]


def test_a_system_with_chinese_keeps_its_fonts(qapp):
    chinese = QtGui.QFontDatabase.families(QtGui.QFontDatabase.WritingSystem.SimplifiedChinese)
    if not chinese or fonts.FAMILY in QtGui.QFontDatabase.families():
        pytest.skip("this machine has no font of its own for Simplified Chinese")
    before = QtGui.QFont(qapp.font())
    assert fonts.register_chinese_font(qapp) is None
    assert qapp.font() == before
    assert fonts.FAMILY not in QtGui.QFontDatabase.families()


def test_the_bundle_carries_the_font_where_the_application_looks(monkeypatch):
    spec = ROOT / "installer" / "rotvis.spec"
    (analysis,) = [node for node in ast.walk(ast.parse(spec.read_text()))
                   if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "Analysis"]
    (datas,) = [keyword.value for keyword in analysis.keywords if keyword.arg == "datas"]
    names = {"__builtins__": {}, "ROOT": ROOT, "str": str}
    carried = {eval(compile(ast.Expression(entry), str(spec), "eval"), names)
               for entry in datas.elts}
    monkeypatch.setattr(sys, "_MEIPASS", "/bundle", raising=False)
    in_bundle = fonts.shipped_font_path().relative_to("/bundle").parent.as_posix()
    for name in (fonts.FONT_FILE, "OFL.txt"):
        source = ROOT / "resources" / "fonts" / name
        assert source.is_file()
        assert (str(source), in_bundle) in carried, f"{spec} does not carry {name}"
