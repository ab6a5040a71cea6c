"""The languages: the Chinese .ts complete, its placeholders those of the English, the .ts
current with the sources and the .qm built from it; the wizards in Chinese once it is
installed (Qt's own buttons too); the language chosen from the setting, else the locale."""

from __future__ import annotations

import ast
import gc
import re
import shutil
import string
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from app.gui import i18n
from app.gui.qt import QtCore, QtWidgets

ROOT = Path(__file__).resolve().parents[1]
TS = i18n.translations_dir() / "rotvis_zh_CN.ts"
QM = TS.with_suffix(".qm")
# the files whose every user-visible string is wrapped (the others' owners add theirs)
WRAPPED = ["wizards/axes.py", "wizards/offset.py", "wizards/localize.py", "export_dialog.py",
           "wizards/job_page.py", "worker.py"]


def _tool(name: str) -> str:
    """pyside6-lupdate or pyside6-lrelease of this environment."""
    found = (shutil.which(f"pyside6-{name}", path=str(Path(sys.executable).parent))
             or shutil.which(f"pyside6-{name}"))
    if found is None:
        pytest.skip(f"pyside6-{name} is not installed here")
    return found


def _messages(path: Path) -> dict[tuple[str, str], ET.Element]:
    """(context, source) -> its <translation>, leaving out obsolete and vanished ones."""
    found = {}
    for context in ET.parse(path).getroot().iter("context"):
        name = context.findtext("name")
        for message in context.iter("message"):
            translation = message.find("translation")
            if translation.get("type") not in ("obsolete", "vanished"):
                found[(name, message.findtext("source"))] = translation
    return found


def _placeholders(text: str) -> set[tuple[str, str, str | None]]:
    """The {name:format!conversion} fields of a str.format template."""
    return {(name, spec, conversion) for _, name, spec, conversion
            in string.Formatter().parse(text) if name is not None}


@pytest.fixture
def chinese(qapp):
    """zh_CN installed for one test, English again after it (whatever the test did)."""
    installed = i18n.install_translators("zh_CN", qapp)
    yield installed
    i18n.remove_translators(qapp)


@pytest.fixture
def settings(tmp_path):
    return QtCore.QSettings(str(tmp_path / "settings.ini"), QtCore.QSettings.IniFormat)


# --- the files -------------------------------------------------------------------------

def test_every_text_is_translated_with_the_placeholders_of_its_source():
    messages = _messages(TS)
    assert len(messages) > 100
    wrong = []
    for (context, source), translation in messages.items():
        text = translation.text or ""
        if translation.get("type") == "unfinished" or not text.strip():
            wrong.append(f"{context}: {source!r} is not translated")
            continue
        try:
            same = _placeholders(source) == _placeholders(text)
        except ValueError as exc:  # a brace unbalanced
            wrong.append(f"{context}: {text!r}: {exc}")
            continue
        if not same:
            wrong.append(f"{context}: {source!r} has {sorted(_placeholders(source))}, its "
                         f"translation {text!r} has {sorted(_placeholders(text))}")
    assert not wrong, "\n".join(wrong)


def test_the_ts_holds_every_text_of_the_sources(tmp_path):
    """lupdate on a copy finds no text the committed .ts lacks: `make translations` ran."""
    copy = tmp_path / TS.name
    shutil.copy(TS, copy)
    subprocess.run([_tool("lupdate"), *sorted(map(str, (ROOT / "app" / "gui").rglob("*.py"))),
                    "-locations", "none", "-no-obsolete", "-source-language", "en",
                    "-target-language", "zh_CN", "-ts", str(copy)],
                   check=True, capture_output=True)
    missing = set(_messages(copy)) - set(_messages(TS))
    gone = set(_messages(TS)) - set(_messages(copy))
    assert not missing and not gone, (f"run make translations: new texts {sorted(missing)}, "
                                      f"texts gone {sorted(gone)}")


def test_the_qm_is_built_from_the_ts(qapp):
    """The .qm the application loads says what the .ts says, message by message (its
    bytes may differ between lrelease versions)."""
    from app.gui.qt import QtCore

    translator = QtCore.QTranslator()
    assert translator.load(str(QM))
    stale = [(context, source) for (context, source), translation in _messages(TS).items()
             if translator.translate(context, source) != translation.text]
    assert not stale, f"run make translations: the .qm is stale for {stale[:3]}"


def _text_arguments(call: ast.Call) -> list[ast.expr]:
    """The arguments of a Qt call that are shown to the user."""
    func = call.func
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
    positions = {"setTitle": [0], "setSubTitle": [0], "setText": [0], "setWindowTitle": [0],
                 "setPlaceholderText": [0], "setToolTip": [0], "addRow": [0],
                 "addItem": [0], "addItems": [0], "setHorizontalHeaderLabels": [0],
                 "QLabel": [0], "QPushButton": [0], "QRadioButton": [0], "QCheckBox": [0],
                 "QGroupBox": [0], "setLabel": [1], "log": [0], "emit": [0],
                 "getOpenFileName": [1, 3], "getSaveFileName": [1, 3]}.get(name, [])
    chosen = [call.args[k] for k in positions if k < len(call.args)]
    return chosen + [k.value for k in call.keywords if k.arg == "name"]


def _bare_text(node: ast.expr) -> bool:
    """Whether an expression holds words not passed through tr()/translate()."""
    if isinstance(node, ast.Call):
        return False
    if isinstance(node, ast.Constant):
        return isinstance(node.value, str) and re.search("[A-Za-z]", node.value) is not None
    if isinstance(node, ast.JoinedStr):
        return any(_bare_text(part) for part in node.values if isinstance(part, ast.Constant))
    return any(_bare_text(child) for child in ast.iter_child_nodes(node)
               if isinstance(child, ast.expr))


def _unwrapped(source: str) -> list[str]:
    """Bare words in what a widget shows, and texts in tr() or translate() that are not
    literals (lupdate reads nothing else; a name is a lookup of a text marked elsewhere)."""
    wrong = []
    for call in (n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.Call)):
        func = call.func
        called = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
        if called in ("tr", "translate"):
            text = call.args[-1 if called == "translate" else 0] if call.args else None
            if text is not None and not isinstance(text, ast.Constant | ast.Name):
                wrong.append(f"line {call.lineno}: {called}() of a text lupdate cannot read")
        elif any(_bare_text(arg) for arg in _text_arguments(call)):
            wrong.append(f"line {call.lineno}: {called}() shows untranslated text")
    return wrong


@pytest.mark.parametrize("name", WRAPPED)
def test_user_visible_strings_go_through_tr(name):
    wrong = _unwrapped((ROOT / "app" / "gui" / name).read_text())
    assert not wrong, "\n".join(wrong)


def test_the_check_of_wrapped_strings_finds_what_lupdate_would_miss():
    source = """
label = QtWidgets.QLabel("no image")
page.setTitle(f"step {k}")
plot.setLabel("bottom", "x (mm)")
plot.plot(x, y, name="cameras")
self.status.setText(self.tr(f"{n} frames"))
box.addItem(("Aligned: " if ok else "Not aligned: ") + self.tr("x"))
self.setTitle(self.tr("fine"))
plot.setLabel("left", self.tr("z (mm)"))
self.status.setText(self.tr("{n} frames").format(n=3))
self.status.setText(str(exc))
form.addRow("", widget)
text = QtCore.QCoreApplication.translate("Progress", stage)
"""
    assert sorted(int(line.split(":")[0].split()[1]) for line in _unwrapped(source)) == [
        2, 3, 4, 5, 6, 7]


def test_the_stages_of_core_jobs_are_in_the_translations():
    from app.gui.wizards.job_page import STAGES

    stages = set()
    for path in (ROOT / "core").rglob("*.py"):
        stages |= set(re.findall(r"(?:Progress\(\s*|stage: str = |stage=)\"([^\"{]+)\"",
                                 path.read_text()))
    assert stages and stages <= set(STAGES), f"not in job_page.STAGES: {stages - set(STAGES)}"


# --- installed -------------------------------------------------------------------------

def test_the_export_dialog_in_chinese(chinese, qtbot, tmp_path):
    import yaml

    from app.gui.export_dialog import ExportDialog

    assert len(chinese) == 2  # rotvis's own and Qt's qtbase
    calibration = tmp_path / "calibration.yaml"
    calibration.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {"main": {
        "image_size": [640, 480], "camera_matrix": [[500, 0, 320], [0, 500, 240], [0, 0, 1]],
        "dist_coeffs": [0, 0, 0, 0, 0]}}}))
    dialog = ExportDialog(calibration)
    qtbot.addWidget(dialog)
    assert dialog.windowTitle() == "导出"
    labels = {w.text() for w in dialog.findChildren(QtWidgets.QLabel)}
    assert {"相机", "格式", "文件"} <= labels
    assert dialog.format.itemText(1) == "ROS（camera_info 格式）"
    buttons = {b.text() for b in dialog.findChildren(QtWidgets.QPushButton)}
    assert buttons == {"保存", "关闭", "浏览…"}
    assert dialog.export() and dialog.status.text().startswith("已写入 ")
    assert Path(dialog.path.text()).name == "main_opencv.yaml"


def test_the_offset_wizard_in_chinese(chinese, qtbot, tmp_path):
    from app.gui.wizards.offset import OffsetWizard
    from core.acquisition.hardware import simulated_hardware
    from devices.rig_devices import connect

    pool = QtCore.QThreadPool()
    devices = connect(simulated_hardware())
    wizard = OffsetWizard(tmp_path, pool, devices, lambda line: None)
    qtbot.addWidget(wizard)
    wizard.show()
    plan = wizard.page(0)
    assert wizard.windowTitle() == "光心到方位轴的距离"
    assert plan.title() == "扫描方案" and "规划器" in plan.subTitle()
    assert "下一步" in wizard.button(QtWidgets.QWizard.NextButton).text()  # Qt's qtbase
    assert wizard.button(QtWidgets.QWizard.CancelButton).text() == "取消"
    plan.accuracy.setValue(0.1)
    with qtbot.waitSignal(plan.planned, timeout=60000):
        plan.plan()  # a sentence with numbers, through its placeholders
    assert "预计" in plan.suggestion.text() and "{" not in plan.suggestion.text()
    assert wizard.page(1).cancel_button.text() == "停止"  # the sweep's Stop
    pool.waitForDone(5000)
    devices.close()


def test_english_again_once_the_translators_are_out(qapp, qtbot, tmp_path):
    from app.gui.wizards.axes import AxesWizard

    i18n.install_translators("zh_CN", qapp)
    i18n.install_translators("zh_CN", qapp)  # a second call replaces, does not stack
    assert len(qapp.findChildren(QtCore.QTranslator, "rotvis-translator")) == 2
    gc.collect()  # the application keeps them
    assert QtCore.QCoreApplication.translate("AxesWizard", "Auxiliary cameras and axes") \
        == "辅助相机与转轴"
    assert i18n.install_translators("en", qapp) == []
    assert not qapp.findChildren(QtCore.QTranslator, "rotvis-translator")
    from core.acquisition.hardware import simulated_hardware
    from devices.rig_devices import connect

    wizard = AxesWizard(tmp_path, QtCore.QThreadPool(), connect(simulated_hardware()),
                        lambda line: None)
    qtbot.addWidget(wizard)
    assert wizard.windowTitle() == "Auxiliary cameras and axes"
    assert wizard.page(0).title() == "The images"
    with pytest.raises(ValueError, match="unknown language"):
        i18n.install_translators("fr", qapp)


# --- the choice ------------------------------------------------------------------------

@pytest.mark.parametrize(("locale", "language"), [
    (QtCore.QLocale(QtCore.QLocale.Chinese, QtCore.QLocale.China), "zh_CN"),
    (QtCore.QLocale("zh_TW"), "zh_CN"),
    (QtCore.QLocale("zh_Hant_HK"), "zh_CN"),
    (QtCore.QLocale("en_US"), "en"),
    (QtCore.QLocale("de_DE"), "en"),
    (QtCore.QLocale("ja_JP"), "en"),
    (QtCore.QLocale.c(), "en"),
])
def test_the_language_follows_the_locale(settings, locale, language):
    assert i18n.system_language(locale) == language
    assert i18n.choose_language(settings, locale) == language


def test_the_saved_setting_wins_over_the_locale(settings):
    chinese, german = QtCore.QLocale("zh_CN"), QtCore.QLocale("de_DE")
    assert i18n.choose_language(settings) == i18n.system_language(QtCore.QLocale.system())
    i18n.save_language(settings, "en")
    assert i18n.choose_language(settings, chinese) == "en"
    i18n.save_language(settings, "zh_CN")
    assert i18n.choose_language(settings, german) == "zh_CN"
    settings.sync()
    reread = QtCore.QSettings(settings.fileName(), QtCore.QSettings.IniFormat)
    assert i18n.choose_language(reread, german) == "zh_CN"
    i18n.save_language(settings, None)  # follow the system again
    assert i18n.choose_language(settings, german) == "en"
    settings.setValue("language", "fr")  # not offered: the system's
    assert i18n.choose_language(settings, chinese) == "zh_CN"
    with pytest.raises(ValueError, match="unknown language"):
        i18n.save_language(settings, "fr")
    assert set(i18n.LANGUAGES) == {"en", "zh_CN"}


def test_the_catalog_of_cores_sentences_is_the_one_its_sources_give():
    from app.gui.core_catalog import CATALOG, catalog_source, core_templates

    assert CATALOG.read_text(encoding="utf-8") == catalog_source(), (
        "run make translations: app/gui/core_texts.py is not the catalog of core's sources")
    assert "{image}: rejected as an outlier ({rms_px:.3f} px RMS)" in core_templates()


def test_cores_sentences_read_in_chinese_with_their_parameters(qapp):
    import pickle

    import yaml

    from core.errors import InputError, WorkerLost
    from core.messages import say

    outlier = say("{image}: rejected as an outlier ({rms_px:.3f} px RMS)", image="v07.png",
                  rms_px=0.51234)
    assert outlier == "v07.png: rejected as an outlier (0.512 px RMS)"  # English as it was
    assert pickle.loads(pickle.dumps(outlier)).params == outlier.params
    assert yaml.safe_load(yaml.safe_dump([outlier])) == [str(outlier)]
    nested = say("{image}: {reason}; {missing}", image="a.png", reason="unreadable",
                 missing=say("frame left out"))
    try:
        i18n.install_translators("zh_CN")
        assert i18n.translated(outlier) == "v07.png：作为离群值剔除（RMS 0.512 px）"
        assert i18n.translated(nested) == "a.png：unreadable；该帧已剔除"
        assert i18n.translated("not one of core's") == "not one of core's"
        error = InputError(say("frame left out"), "imageset.yaml")
        assert i18n.error_sentence(error) == "imageset.yaml: 该帧已剔除"
        assert i18n.error_sentence(WorkerLost(say("frame left out"))) == "该帧已剔除"
    finally:
        i18n.remove_translators()


def test_a_budgets_parts_read_in_chinese(qapp, full_prediction_parts):
    """The parts of the chain a budget names (`core.planning.prediction`), which the
    wizards show where a requirement cannot be met: in Chinese, each camera's and
    position's name kept."""
    try:
        i18n.install_translators("zh_CN")
        read = {str(part): i18n.translated(part) for part in full_prediction_parts}
    finally:
        i18n.remove_translators()
    assert read["turntable readings"] == "转台读数"
    assert read["aux1's intrinsics views"] == "aux1 的内参视图"
    assert read["P03's frames"] == "P03 的帧"
    assert all(english != chinese for english, chinese in read.items()), read


@pytest.fixture(scope="module")
def full_prediction_parts():
    """Every part of the budget of P03's position in the twin's `full` plan (projected)."""
    from core.planning.noises import Noises
    from core.planning.prediction import predict
    from core.twin.projected import projected_set

    planned = projected_set("full", 0, noise_px=0.0)
    prediction = predict(planned.imageset, planned.frames, planned.truth,
                         Noises(0.02, 0.003))
    return [share.part for share in prediction.budget("positions.P03_mm")]


def test_errors_that_core_and_devices_raise_read_in_chinese(qapp, tmp_path):
    """What an operator meets first, raised for real: a missing file, a wrong value in
    a calibration file (its expectation translated too), a port that cannot be opened
    and a controller that stops answering over a pseudo-terminal."""
    from core.calibration.document import load_calibration
    from core.errors import DeviceError, InputError
    from devices.emulators.pi_gcs import PiGcsEmulator
    from devices.emulators.pty_server import PtyServer
    from devices.registry import open_controller

    broken = tmp_path / "calibration.yaml"
    broken.write_text("rotvis_calibration: 2\ncameras:\n  main:\n    image_size: [640, 480]\n"
                      "    camera_matrix: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\n"
                      "    dist_coeffs: [0, 0, 0, 0, 0]\n    rms_px: many\n")
    raised = []
    for path in (tmp_path / "absent.yaml", broken):
        with pytest.raises(InputError) as error:
            load_calibration(path)
        raised.append(error.value)
    with pytest.raises(DeviceError) as error:
        open_controller("pi-gcs", "/dev/rotvis-no-such-port")
    raised.append(error.value)
    with PtyServer(PiGcsEmulator()) as server:
        controller = open_controller("pi-gcs", server.port)
        try:
            server.emulator.mute = True
            with pytest.raises(DeviceError) as error:
                controller.position("1")
            raised.append(error.value)
        finally:
            server.emulator.mute = False
            controller.close()
    assert "'rms_px' must be a number, not 'many'" in str(raised[1])  # English as it was
    try:
        i18n.install_translators("zh_CN")
        sentences = [i18n.error_sentence(e) for e in raised]
    finally:
        i18n.remove_translators()
    assert sentences[0] == f"{tmp_path / 'absent.yaml'}: 找不到文件"
    assert sentences[1].endswith(": 'rms_px' 必须是数，而不是 'many'")
    assert sentences[2].startswith("pi-gcs") and "无法打开端口（" in sentences[2]
    assert sentences[3].endswith("1 秒内没有应答"), sentences[3]


def test_why_a_board_was_not_found_reads_in_chinese_from_the_cache_too(qapp, tmp_path):
    """A detection's reason keeps its template through the detection cache."""
    import cv2
    import numpy as np

    from core.detection.images import detect_file
    from core.geometry.targets import Target

    blank = tmp_path / "blank.png"
    cv2.imwrite(str(blank), np.full((480, 640), 128, np.uint8))
    board = Target("chessboard", (9, 6), 20.0)
    cache = str(tmp_path / "cache")
    fresh = detect_file(blank, board, cache)
    cached = detect_file(blank, board, cache)
    assert cached.cached and not fresh.cached
    assert fresh.reason == cached.reason == "no 9x6 chessboard found"
    try:
        i18n.install_translators("zh_CN")
        assert [i18n.translated(d.reason) for d in (fresh, cached)] == ["未找到 9x6 的棋盘格"] * 2
    finally:
        i18n.remove_translators()


def test_why_a_result_is_stale_reads_in_chinese_from_the_file(qapp, tmp_path):
    """The alignment moved the main camera: calibration.yaml keeps the reason with its
    template, so that read again it is still translated (the English stays the file's
    stale_because); a reason written by another tool stays as it is."""
    import yaml

    from core.calibration.document import load_calibration, save_calibration
    from core.project import CalibrationFile, moved_by_the_alignment
    from core.twin.projected import projected_set

    path = tmp_path / "calibration.yaml"
    save_calibration(path, projected_set("full", 0).truth)
    CalibrationFile(path).record_camera_moved("main", moved_by_the_alignment("main"))
    written = yaml.safe_load(path.read_text())["turntable"]
    assert written["stale_because"].startswith("the main camera was moved by the alignment of ")
    because = load_calibration(path).turntable.validity.stale_because
    assert because == written["stale_because"]
    written["stale_because_says"] = {"template": "{gone}", "params": {}}  # does not format
    try:
        i18n.install_translators("zh_CN")
        assert i18n.translated(because).startswith("main 相机已在 20")
        assert i18n.translated(because).endswith(" 的对准中被移动")
    finally:
        i18n.remove_translators()
    from core.messages import sentence_from_document

    assert sentence_from_document(written["stale_because_says"], "as written") == "as written"


def test_a_stale_project_reads_in_chinese_in_the_chain_and_the_export(chinese, qtbot,
                                                                     tmp_path):
    """The main camera moved: the chain's next step gives the reason in Chinese, and the
    export's refusal names the wizard and the dialog's own box, not the command line's
    step and option (--allow-stale)."""
    import re

    from app.gui.chain_view import ChainView
    from app.gui.export_dialog import ExportDialog
    from core.calibration.document import save_calibration
    from core.project import CalibrationFile, moved_as_said
    from core.twin.projected import projected_set

    path = tmp_path / "calibration.yaml"
    save_calibration(path, projected_set("full", 0).truth)
    written = CalibrationFile(path).record_camera_moved("main", moved_as_said("main"))
    chain = ChainView(None)
    qtbot.addWidget(chain)
    chain.show_chain(written.calibration, ["main"])
    said = chain.next_label.text()
    assert said.startswith("下一步：重新进行主相机配准") and "相机已在其位移台上移动" in said
    assert set(re.findall(r"[A-Za-z]{3,}", said)) == {"main"}
    dialog = ExportDialog(path)
    qtbot.addWidget(dialog)
    dialog.format.setCurrentIndex(dialog.format.findData("urdf"))
    assert not dialog.export()
    refusal = dialog.status.text()
    assert "辅助相机与转轴" in refusal and f"“{dialog.allow_stale.text()}”" in refusal
    assert set(re.findall(r"[A-Za-z]{3,}", refusal)) == {"main"}


def test_why_rotvis_moved_made_a_result_stale_reads_in_chinese(qapp, tmp_path, capsys):
    """`rotvis moved` without --because writes its reason with its template, so that the
    application reads it in Chinese (the operator's own words stay as they are)."""
    from app.cli.main import main
    from core.calibration.document import load_calibration, save_calibration
    from core.twin.projected import projected_set

    path = tmp_path / "calibration.yaml"
    save_calibration(path, projected_set("full", 0).truth)
    assert main(["moved", str(path)]) == 0
    because = load_calibration(path).turntable.validity.stale_because
    assert because.startswith("the main camera was moved on its stage, as the operator said")
    try:
        i18n.install_translators("zh_CN")
        assert i18n.translated(because).startswith("操作员在 20")
    finally:
        i18n.remove_translators()


COMMAND_LINE_WORDS = re.compile(r" --[a-z]|\(rotvis [a-z]+|\bthe [a-z]+ step (first|again)")


def test_cores_sentences_that_name_the_command_line_have_the_applications_words():
    """Every template of core's that tells the operator of an option, a command or a step
    as the command line calls it has the application's words, with no placeholder of its
    own, and those name no option."""
    from app.gui.application_words import APPLICATION_WORDS
    from app.gui.core_catalog import core_templates

    templates = core_templates()
    naming = {t for t in templates if COMMAND_LINE_WORDS.search(t)}
    assert naming and naming <= set(APPLICATION_WORDS), sorted(naming - set(APPLICATION_WORDS))
    assert set(APPLICATION_WORDS) <= set(templates)  # none left of a sentence gone
    for template, words in APPLICATION_WORDS.items():
        assert _placeholders(words) <= _placeholders(template), words
        assert not COMMAND_LINE_WORDS.search(words), words


@pytest.mark.parametrize("language", ["en", "zh_CN"])
def test_the_application_names_its_wizard_where_the_command_line_names_an_option(
        qapp, language):
    from core.errors import InputError
    from core.messages import say

    error = InputError(say("no intrinsics for camera {camera}: give intrinsics frames or an "
                           "earlier calibration (--calib)", camera="aux2"), "imageset.yaml")
    assert "--calib" in str(error)  # the command line's words stay
    try:
        i18n.install_translators(language)
        said = i18n.error_sentence(error)
    finally:
        i18n.remove_translators()
    assert "--calib" not in said and said.startswith("imageset.yaml: ")
    assert ("Camera intrinsics" if language == "en" else "相机内参") in said
