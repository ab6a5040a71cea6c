"""Targets to print: the SVG drawn back into an image and detected by rotvis at the
right scale and orientation, the PDF's page size, and bad options."""

from __future__ import annotations

import re

import numpy as np
import pytest

from app.cli.main import main
from core.detection.points import detect_target
from core.formats.patterns import sheet, svg
from core.geometry.targets import Target

PIXELS_PER_MM = 4.0


def _rendered(text: str, width_mm: float, height_mm: float) -> np.ndarray:
    """The SVG drawn by Qt at PIXELS_PER_MM, greyscale."""
    import os

    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6 import QtCore, QtGui, QtSvg

    QtGui.QGuiApplication.instance() or QtGui.QGuiApplication([])
    renderer = QtSvg.QSvgRenderer(QtCore.QByteArray(text.encode()))
    image = QtGui.QImage(int(width_mm * PIXELS_PER_MM), int(height_mm * PIXELS_PER_MM),
                         QtGui.QImage.Format_Grayscale8)
    image.fill(255)
    painter = QtGui.QPainter(image)
    renderer.render(painter)
    painter.end()
    bits = image.constBits()
    return np.frombuffer(bits, np.uint8).reshape(image.height(),
                                                 image.bytesPerLine())[:, :image.width()].copy()


@pytest.mark.parametrize("target", [Target("chessboard", (11, 8), 15.0),
                                    Target("circles", (7, 7), 15.0, diameter_mm=7.5),
                                    Target("charuco", (7, 5), 30.0, dictionary="DICT_4X4_50",
                                           marker_mm=22.0)])
def test_the_printed_sheet_is_detected_at_its_scale(target):
    page = sheet(target)
    gray = _rendered(svg(page), page.width_mm, page.height_mm)
    points, ids, _ = detect_target(gray, target)
    assert len(ids) == target.point_count
    first, second = points[list(ids).index(0)], points[list(ids).index(1)]
    spacing_px = np.linalg.norm(second - first)
    assert spacing_px == pytest.approx(target.spacing_mm * PIXELS_PER_MM, rel=0.01)
    assert second[0] > first[0]  # point 0 first along the top row, as the board frame says


def test_the_pdf_page_is_the_sheets_size(tmp_path, capsys):
    out = tmp_path / "board.pdf"
    assert main(["pattern", "--type", "chessboard", "--grid", "9x6", "--spacing", "20",
                 "-o", str(out), "-o", str(tmp_path / "board.svg")]) == 0
    data = out.read_bytes()
    assert data.startswith(b"%PDF")
    box = [float(v) for v in re.search(rb"/MediaBox \[([^\]]+)\]", data).group(1).split()]
    page = sheet(Target("chessboard", (9, 6), 20.0))
    assert (box[2] - box[0]) * 25.4 / 72 == pytest.approx(page.width_mm, abs=0.5)
    assert (box[3] - box[1]) * 25.4 / 72 == pytest.approx(page.height_mm, abs=0.5)
    assert "100 mm" in capsys.readouterr().out


def test_bad_options(tmp_path, capsys):
    assert main(["pattern", "--type", "chessboard", "--grid", "11by8", "--spacing", "15",
                 "-o", str(tmp_path / "x.svg")]) == 2
    assert main(["pattern", "--type", "circles", "--grid", "7x7", "--spacing", "15",
                 "--diameter", "20", "-o", str(tmp_path / "x.svg")]) == 2
    assert "too large" in capsys.readouterr().err
    assert main(["pattern", "--type", "chessboard", "--grid", "7x7", "--spacing", "15",
                 "-o", str(tmp_path / "x.png")]) == 2
    assert not list(tmp_path.iterdir())


def test_the_pdf_drawing_is_detected_at_its_scale():
    """The PDF's drawing (`draw_sheet`) on an image of the same resolution logic."""
    import os

    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6 import QtGui

    from app.cli.patterns import draw_sheet

    QtGui.QGuiApplication.instance() or QtGui.QGuiApplication([])
    target = Target("circles", (7, 7), 15.0, diameter_mm=7.5)
    page = sheet(target)
    image = QtGui.QImage(int(page.width_mm * PIXELS_PER_MM), int(page.height_mm * PIXELS_PER_MM),
                         QtGui.QImage.Format_Grayscale8)
    image.setDotsPerMeterX(int(PIXELS_PER_MM * 1000))
    image.setDotsPerMeterY(int(PIXELS_PER_MM * 1000))
    image.fill(255)
    painter = QtGui.QPainter(image)
    draw_sheet(painter, page, PIXELS_PER_MM)
    painter.end()
    gray = np.frombuffer(image.constBits(), np.uint8).reshape(
        image.height(), image.bytesPerLine())[:, :image.width()].copy()
    points, ids, _ = detect_target(gray, target)
    assert len(ids) == 49
    spacing = np.linalg.norm(points[list(ids).index(1)] - points[list(ids).index(0)])
    assert spacing == pytest.approx(15.0 * PIXELS_PER_MM, rel=0.01)
