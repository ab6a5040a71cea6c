"""A target shown on a screen: laid out on whole pixels and detected where and at the
scale the layout says, its manifest entry exact (pixels times the pitch), too big a
target refused in one sentence; the dialog (offscreen) from the monitor's pitch to the
entry, and the full-screen window grabbed and detected."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from core.detection.points import detect_target
from core.errors import InputError
from core.formats.patterns import SCREEN_MARGIN, Sheet, board_size_mm, draw_pixels, fit_to_screen
from core.geometry.targets import Target

SEED_PITCH_MM = 0.2835
FULL_HD = (1920, 1080)


@pytest.mark.parametrize("kind, grid", [("chessboard", (11, 8)), ("circles", (7, 7)),
                                        ("acircles", (4, 11)), ("charuco", (7, 5))])
def test_the_drawn_target_is_detected_at_its_whole_pixels(kind, grid):
    shown = fit_to_screen(kind, grid, FULL_HD, SEED_PITCH_MM)
    image = shown.image()
    assert image.shape == (1080, 1920) and image.dtype == np.uint8
    points, ids, _ = detect_target(image, shown.target)
    assert len(ids) == shown.target.point_count
    assert np.abs(points - shown.points_px()[ids]).max() < 0.05  # where the layout says
    first, second = points[list(ids).index(0)], points[list(ids).index(1)]
    units = np.linalg.norm(np.subtract(*shown.target.object_points()[[1, 0], :2]))
    units /= shown.target.spacing_mm  # point 1 is this many spacings from point 0
    assert np.linalg.norm(second - first) / units == pytest.approx(shown.spacing_px, abs=0.02)
    assert second[0] > first[0]  # point 0 first along the top row


@pytest.mark.parametrize("kind, grid", [("chessboard", (11, 8)), ("circles", (7, 7)),
                                        ("charuco", (7, 5))])
def test_the_entry_is_whole_pixels_times_the_pitch(kind, grid):
    shown = fit_to_screen(kind, grid, FULL_HD, SEED_PITCH_MM)
    target = Target.from_spec(shown.target.to_spec(), "entry")
    assert target.spacing_mm == pytest.approx(shown.spacing_px * SEED_PITCH_MM, abs=1e-6)
    for size_mm in (target.diameter_mm, target.marker_mm):
        if size_mm is not None:
            pixels = size_mm / SEED_PITCH_MM
            assert pixels == pytest.approx(round(pixels), abs=1e-5) and round(pixels) >= 8
    # the largest whole spacing that fits within the margin: one more pixel would not
    units = np.array(board_size_mm(target)) / target.spacing_mm
    room = np.array(FULL_HD) - 2 * np.ceil(SCREEN_MARGIN * min(FULL_HD))
    assert (units * shown.spacing_px <= room).all()
    assert (units * (shown.spacing_px + 1) > room).any()


def test_the_rigs_chessboard_on_the_seed_papers_lcd():
    """11x8 inner corners on a 1920x1080 screen: 12x9 squares of 108 px, 30.618 mm,
    centred, each square edge on a pixel boundary (pure black and white)."""
    shown = fit_to_screen("chessboard", (11, 8), FULL_HD, SEED_PITCH_MM)
    assert shown.spacing_px == 108 and shown.target.spacing_mm == 30.618
    assert shown.board_px == (1296, 972) and shown.offset_px == (312, 54)
    image = shown.image()
    assert set(np.unique(image)) == {0, 255}
    row = image[54 + 108 // 2]  # across the top row: 12 squares, black first, white last
    edges = np.flatnonzero(np.diff(row.astype(int))) + 1
    assert list(edges) == [312 + 108 * k for k in range(12)]


def test_a_target_too_big_for_the_screen_says_so():
    with pytest.raises(InputError, match=r"a 60x40 chessboard does not fit on a 800x800 px "
                       r"screen: it would get squares of 11 px, and detection needs at "
                       r"least 16 px; choose a smaller grid or a larger screen"):
        fit_to_screen("chessboard", (60, 40), (800, 800), SEED_PITCH_MM)
    with pytest.raises(InputError, match="markers would be 16 px, under 2 px for each of "
                       "their 9 cells"):
        fit_to_screen("charuco", (40, 30), (880, 680), SEED_PITCH_MM, "DICT_7X7_1000")
    with pytest.raises(InputError, match="positive size and pixel pitch"):
        fit_to_screen("chessboard", (11, 8), FULL_HD, 0.0)
    with pytest.raises(InputError, match="unknown target type"):
        fit_to_screen("dartboard", (11, 8), FULL_HD, SEED_PITCH_MM)


def test_pixels_are_grey_by_the_fraction_a_shape_covers():
    page = Sheet(10.0, 10.0, rectangles=[(0.25, 0.0, 0.5, 1.0)], discs=[(2.0, 0.5, 0.5)])
    image = draw_pixels(page, (12, 3), 4.0, offset_px=(0.0, 0.5))
    # the rectangle spans x 1..3 px, y 0.5..4.5 px (cut by the image's 3 rows)
    assert list(image[1, :4]) == [255, 0, 0, 255] and list(image[0, :4]) == [255, 128, 128, 255]
    disc = 255 - image[:, 6:10].astype(float)  # the disc of 2 px radius about (8, 2.5)
    assert (disc[:, :2].sum() == pytest.approx(disc[:, 2:].sum()))  # symmetric about x = 8


# --- the dialog and the full-screen window --------------------------------------------

class _FakeScreen:
    """A QScreen's answers for a 4K monitor at 150 % (1.5 device pixels a logical one)."""

    def geometry(self):
        from app.gui.qt import QtCore

        return QtCore.QRect(0, 0, 2560, 1440)

    def devicePixelRatio(self):
        return 1.5

    def physicalSize(self):
        from app.gui.qt import QtCore

        return QtCore.QSizeF(596.7, 335.7)


def test_the_pitch_counts_device_pixels():
    from app.gui.target_screen import device_size_px, reported_pitch_mm

    assert device_size_px(_FakeScreen()) == (3840, 2160)
    assert reported_pitch_mm(_FakeScreen()) == pytest.approx(596.7 / 3840)


def _grey(widget) -> np.ndarray:
    from app.gui.qt import QtGui

    image = widget.grab().toImage().convertToFormat(QtGui.QImage.Format_Grayscale8)
    return np.frombuffer(image.constBits(), np.uint8).reshape(
        image.height(), image.bytesPerLine())[:, :image.width()].copy()


@pytest.fixture
def dialog(qtbot):
    from app.gui.target_screen import ScreenTargetDialog

    shown = ScreenTargetDialog()
    qtbot.addWidget(shown)
    shown.show()
    return shown


def test_the_dialog_gives_the_entry_and_shows_it_full_screen(dialog, qtbot):
    from app.gui.qt import QtCore, QtGui
    from app.gui.target_screen import device_size_px, reported_pitch_mm

    screen = QtGui.QGuiApplication.screens()[0]
    dialog.screen.setCurrentIndex(0)
    assert dialog.pitch.value() == pytest.approx(reported_pitch_mm(screen), abs=1e-4)
    assert "0.2835" in dialog.pitch_note.text()
    dialog.pitch.setValue(SEED_PITCH_MM)
    width, height = device_size_px(screen)
    expected = fit_to_screen("chessboard", (11, 8), (width, height), SEED_PITCH_MM)
    entry = yaml.safe_load(dialog.entry.toPlainText())
    target = Target.from_spec(entry["screen"], "the dialog's entry")
    assert target == expected.target and target.grid == (11, 8)
    assert target.spacing_mm == pytest.approx(expected.spacing_px * SEED_PITCH_MM, abs=1e-6)
    assert f"{expected.spacing_px} px: {target.spacing_mm:g} mm" in dialog.result.text()
    assert dialog.screen.currentText().split(" — ")[0] in dialog.entry.toPlainText()

    window = dialog.show_full_screen()
    qtbot.addWidget(window)
    qtbot.waitExposed(window)
    assert window.isFullScreen() and window.screen() is screen
    grabbed = _grey(window)
    assert grabbed.shape == (height, width)
    assert np.array_equal(grabbed, expected.image())  # 1:1, nothing scaled
    points, ids, _ = detect_target(grabbed, target)
    assert len(ids) == 88
    spacing = np.linalg.norm(points[1] - points[0])
    assert spacing == pytest.approx(expected.spacing_px, abs=0.02)
    qtbot.keyClick(window, QtCore.Qt.Key_Escape)
    assert not window.isVisible()
    window = dialog.show_full_screen()
    qtbot.addWidget(window)
    qtbot.waitExposed(window)
    qtbot.mouseClick(window, QtCore.Qt.LeftButton)
    assert not window.isVisible()


def test_the_dialog_follows_the_kind_and_refuses_what_does_not_fit(dialog):
    dialog.kind.setCurrentIndex(dialog.kind.findData("charuco"))
    assert dialog.grid_label.text() == "Squares" and dialog.form.isRowVisible(dialog.dictionary)
    dialog.columns.setValue(7)
    dialog.rows.setValue(5)
    assert Target.from_spec(yaml.safe_load(dialog.entry.toPlainText())["screen"],
                            "entry").dictionary == "DICT_4X4_50"
    dialog.kind.setCurrentIndex(dialog.kind.findData("circles"))
    assert dialog.grid_label.text() == "Dots" and not dialog.form.isRowVisible(dialog.dictionary)
    assert "Dots " in dialog.result.text() and "apart" in dialog.result.text()
    dialog.columns.setValue(90)
    assert "does not fit" in dialog.status.text() and "\n" not in dialog.status.text()
    assert not dialog.show_button.isEnabled() and not dialog.entry.toPlainText()
    assert dialog.show_full_screen() is None


def test_copy_and_save_the_entry(dialog, tmp_path):
    from app.gui.qt import QtGui

    dialog.copy()
    assert QtGui.QGuiApplication.clipboard().text() == dialog.entry.toPlainText()
    path = tmp_path / "screen_target.yaml"
    assert dialog.save(str(path)) and str(path) in dialog.status.text()
    saved = yaml.safe_load(path.read_text())
    assert Target.from_spec(saved["screen"], str(path)) == dialog.fitted.target
    assert not dialog.save(str(tmp_path / "no" / "such" / "entry.yaml"))
    assert "does not exist" in dialog.status.text()
