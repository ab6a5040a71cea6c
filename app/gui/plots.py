"""What the wizards' 3D views and 2D charts share.

The 3D view (`RigView`) shows the rig in one camera's frame (main, or the reference
camera: x right, y down, z forward, mm), drawn with z up (`to_display`): that frame's
axes X, Y, Z from its origin with a tick every so many mm, cameras as frustums, the
turntable's axes as lines, the board's paths, named boards and positions, and a legend
naming every kind of item drawn, the grid's spacing and the ticks' in mm giving the
scale. It is never smaller than VIEW_MINIMUM_PX, in which the legend and the names of the
rig's items are whole.
Its text is drawn by QPainter into an image shown as a texture, facing the viewer at a
point (`Billboard`) or fixed in a corner of the view (`Overlay`): pyqtgraph's GLTextItem
paints with QPainter over the GL widget, which some OpenGL drivers never show.

The 2D charts' axes (`label_axes`) state their values in the unit their label names,
without pyqtgraph's SI prefix (a "(x0.001)" after the label), and leave the labels room.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pyqtgraph.opengl as gl
from OpenGL import GL

from app.gui.qt import QtCore, QtGui, QtWidgets, pyqtgraph
from core.geometry.kinematics import Axis, Pose

# a camera's frame (x right, y down, z forward) as the 3D view draws it: (x, z, -y), z up
DISPLAY_FROM_CAMERA = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], float)
BACKGROUND = (28, 30, 36)  # dark: pyqtgraph's 3D lines blend additively and vanish on white
FRUSTUM_DEPTH_MM = 150.0  # from the optical centre to the frustum's base
FRUSTUM_HALF_WIDTH, FRUSTUM_HALF_HEIGHT = 0.4, 0.3  # of the base, per mm of depth (4:3)
LABEL_OFFSET_PX = (8, 6)  # a name's box from its point, right and up
LABEL_PADDING_PX = 3
LABEL_GROUND = (20, 22, 28, 200)  # the box behind a text: readable over lines and grid
OVERLAY_MARGIN_PX = 8
LEGEND_SWATCH_PX = 22
TEXT_DEPTH = 10  # drawn after every other item (pyqtgraph draws in depth-value order)
LEGEND_DEPTH = TEXT_DEPTH + 1  # and the legend over the names
# text over everything, blended by its alpha (straight, not premultiplied)
TEXT_GL_OPTIONS = {
    GL.GL_DEPTH_TEST: False,
    GL.GL_BLEND: True,
    GL.GL_CULL_FACE: False,
    "glBlendFuncSeparate": (GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE,
                            GL.GL_ONE_MINUS_SRC_ALPHA),
}
VIEW_MINIMUM_PX = (480, 400)  # width, height: the legend's rows and the rig's names whole
FRAME_AXIS_MM, FRAME_TICK_MM = 800.0, 100.0  # the frame's axes: their length (beyond the
# turntable axes, whose names would hide theirs), a tick's step
TURNTABLE_AXIS_HALF_MM = 600.0  # a turntable axis drawn this far either side of its foot
AXIS_LABEL_ROOM_PX = 16  # beyond a chart axis label's length, so that it is never cut
CHART_LEGEND_MARGIN_PX = 10  # a chart legend's distance from its corner
CHART_LEGEND_GROUND = (255, 255, 255, 220)  # readable where it lies over a curve


@dataclass(frozen=True)
class Kind:
    """A kind of item in the 3D view: what it is (in English; the legend's words are
    `RigView.legend_text`), its colour (RGBA, 0 to 1) and how the legend marks it
    ("camera": a frustum, "line", "dot")."""

    name: str
    colour: tuple[float, float, float, float]
    mark: str


MAIN_CAMERA = Kind("main camera", (1.0, 0.78, 0.25, 1.0), "camera")
AUX_CAMERA = Kind("auxiliary camera", (0.4, 0.65, 1.0, 1.0), "camera")
PAN_AXIS = Kind("pan axis", (0.95, 0.3, 0.22, 1.0), "line")
TILT_AXIS = Kind("tilt axis", (0.3, 0.85, 0.38, 1.0), "line")
PAN_PATH = Kind("board's path about pan", (0.95, 0.62, 0.55, 0.8), "line")
TILT_PATH = Kind("board's path about tilt", (0.62, 0.92, 0.62, 0.8), "line")
BOARD = Kind("board", (0.92, 0.92, 0.92, 1.0), "dot")
POSITION = Kind("position", (1.0, 0.5, 0.2, 1.0), "dot")
GRID = Kind("grid", (1.0, 1.0, 1.0, 0.3), "line")
FRAME = Kind("frame's axes", (0.85, 0.55, 1.0, 1.0), "line")


def to_display(points_mm) -> np.ndarray:
    """Points (N, 3) or (3,) of a camera's frame (mm) in the 3D view's (z up, mm)."""
    return np.asarray(points_mm, float) @ DISPLAY_FROM_CAMERA.T


def frustum_segments(pose: Pose, depth_mm: float = FRUSTUM_DEPTH_MM) -> np.ndarray:
    """The pyramid drawn for a camera at `pose` (x_frame = R x_camera + t, mm): its apex
    at the optical centre t, its 4:3 base `depth_mm` ahead along the camera's +z, and a
    triangle on the base's top edge (the image's up, the camera's -y); pairs of points,
    each a line segment (20, 3), in the pose's outer frame (mm)."""
    w, h = FRUSTUM_HALF_WIDTH * depth_mm, FRUSTUM_HALF_HEIGHT * depth_mm
    apex = np.zeros(3)
    corners = np.array([[-w, -h, depth_mm], [w, -h, depth_mm], [w, h, depth_mm],
                        [-w, h, depth_mm]])
    peak, foot_left, foot_right = np.array([[0.0, -1.6 * h, depth_mm], [-0.5 * w, -h, depth_mm],
                                            [0.5 * w, -h, depth_mm]])
    segments = [point for corner in corners for point in (apex, corner)]
    segments += [point for k in range(4) for point in (corners[k], corners[(k + 1) % 4])]
    segments += [foot_left, peak, peak, foot_right]
    return pose.apply(np.array(segments))


def text_image(text: str, colour, device_pixel_ratio: float) -> QtGui.QImage:
    """`text` in `colour` (RGBA, 0 to 1) on a dark rounded box, in the application's
    font, drawn by QPainter one image pixel per screen pixel (`device_pixel_ratio` of
    them per logical pixel); straight RGBA, as a texture takes it."""
    font = QtWidgets.QApplication.font()
    metrics = QtGui.QFontMetricsF(font)
    size = QtCore.QSizeF(metrics.horizontalAdvance(text) + 2 * LABEL_PADDING_PX,
                         metrics.height() + 2 * LABEL_PADDING_PX)
    image = _blank_image(size, device_pixel_ratio)
    painter = QtGui.QPainter(image)
    _paint_ground(painter, size)
    painter.setFont(font)
    painter.setPen(QtGui.QColor.fromRgbF(*colour))
    painter.drawText(QtCore.QRectF(QtCore.QPointF(0, 0), size), QtCore.Qt.AlignCenter, text)
    painter.end()
    return image


def legend_image(entries: list[tuple[Kind, str]], device_pixel_ratio: float) -> QtGui.QImage:
    """The legend: one row per (kind, text), the kind's mark in its colour and the text
    beside it, on a dark rounded box; drawn as `text_image` draws."""
    font = QtWidgets.QApplication.font()
    metrics = QtGui.QFontMetricsF(font)
    row = max(metrics.height(), LEGEND_SWATCH_PX * 0.6) + 2
    width = max((metrics.horizontalAdvance(text) for _, text in entries), default=0.0)
    size = QtCore.QSizeF(width + LEGEND_SWATCH_PX + 5 * LABEL_PADDING_PX,
                         row * len(entries) + 2 * LABEL_PADDING_PX)
    image = _blank_image(size, device_pixel_ratio)
    painter = QtGui.QPainter(image)
    _paint_ground(painter, size)
    painter.setFont(font)
    for k, (kind, text) in enumerate(entries):
        top = LABEL_PADDING_PX + k * row
        swatch = QtCore.QRectF(2 * LABEL_PADDING_PX, top + 2, LEGEND_SWATCH_PX, row - 4)
        _paint_mark(painter, kind, swatch)
        painter.setPen(QtGui.QColor(230, 230, 230))
        painter.drawText(QtCore.QRectF(swatch.right() + 2 * LABEL_PADDING_PX, top, width, row),
                         QtCore.Qt.AlignLeft | QtCore.Qt.AlignVCenter, text)
    painter.end()
    return image


def _blank_image(size: QtCore.QSizeF, device_pixel_ratio: float) -> QtGui.QImage:
    """A transparent straight-RGBA image of `size` logical pixels at the ratio given."""
    image = QtGui.QImage(math.ceil(size.width() * device_pixel_ratio),
                         math.ceil(size.height() * device_pixel_ratio),
                         QtGui.QImage.Format_RGBA8888)
    image.setDevicePixelRatio(device_pixel_ratio)
    image.fill(QtCore.Qt.transparent)
    return image


def _paint_ground(painter: QtGui.QPainter, size: QtCore.QSizeF) -> None:
    """The dark rounded box behind a text, antialiased (text too, from here on)."""
    painter.setRenderHints(QtGui.QPainter.Antialiasing | QtGui.QPainter.TextAntialiasing)
    painter.setPen(QtCore.Qt.NoPen)
    painter.setBrush(QtGui.QColor(*LABEL_GROUND))
    painter.drawRoundedRect(QtCore.QRectF(QtCore.QPointF(0, 0), size), 4, 4)


def _paint_mark(painter: QtGui.QPainter, kind: Kind, box: QtCore.QRectF) -> None:
    """The legend's mark of `kind` in `box`: a frustum seen from the side (apex left), a
    line, or a dot, in the kind's colour."""
    colour = QtGui.QColor.fromRgbF(*kind.colour)
    painter.setPen(QtGui.QPen(colour, 2))
    painter.setBrush(QtCore.Qt.NoBrush)
    middle = box.center().y()
    if kind.mark == "camera":
        painter.drawPolygon(QtGui.QPolygonF([QtCore.QPointF(box.left(), middle),
                                             QtCore.QPointF(box.right(), box.top()),
                                             QtCore.QPointF(box.right(), box.bottom())]))
    elif kind.mark == "line":
        painter.drawLine(QtCore.QPointF(box.left(), middle), QtCore.QPointF(box.right(), middle))
    else:
        painter.setBrush(colour)
        radius = 0.25 * box.height()
        painter.drawEllipse(box.center(), radius, radius)


def texture_data(image: QtGui.QImage) -> np.ndarray:
    """An image's pixels as gl.GLImageItem takes them: (width, height, RGBA) bytes, the
    first column the image's bottom row (the texture's y up)."""
    image = image.convertToFormat(QtGui.QImage.Format_RGBA8888)
    rows = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(),
                                                              image.bytesPerLine())
    pixels = rows[:, :4 * image.width()].reshape(image.height(), image.width(), 4)
    return np.ascontiguousarray(pixels[::-1].transpose(1, 0, 2))


class Billboard(gl.GLImageItem):
    """An image (a text's) facing the viewer with its lower left corner LABEL_OFFSET_PX
    from `position` (the view's frame, mm), one image pixel per screen pixel at any
    distance: placed anew at every paint from the view's projection."""

    def __init__(self, image: QtGui.QImage, position, kind: Kind):
        super().__init__(texture_data(image), glOptions=TEXT_GL_OPTIONS)
        self.image, self.kind = image, kind
        self.position = np.asarray(position, float)
        self.setDepthValue(TEXT_DEPTH)

    def mvpMatrix(self) -> QtGui.QMatrix4x4:
        """The projection with the image square to the eye at the position's depth, its
        texels one screen pixel each (from the projection's focal scale and the view's
        width in pixels)."""
        view = self.view()
        projection = view.currentProjection()
        eye = view.currentModelView().map(QtGui.QVector3D(*self.position))
        ratio = self.image.devicePixelRatio()
        logical_px = 2.0 * abs(eye.z()) / (projection.row(0).x() * view.width())
        placement = QtGui.QMatrix4x4()
        placement.translate(eye)
        placement.scale(logical_px / ratio, logical_px / ratio, 1.0)
        placement.translate(LABEL_OFFSET_PX[0] * ratio, LABEL_OFFSET_PX[1] * ratio, 0.0)
        return projection * placement


class Overlay(gl.GLImageItem):
    """An image (the legend) fixed in the view's bottom left corner (the near side of the
    grid, where the default view shows nothing else), one image pixel per screen pixel,
    over everything drawn."""

    def __init__(self, image: QtGui.QImage):
        super().__init__(texture_data(image), glOptions=TEXT_GL_OPTIONS)
        self.image = image
        self.setDepthValue(LEGEND_DEPTH)

    def show_image(self, image: QtGui.QImage) -> None:
        """`image` in place of the one shown (its texture loaded again at the next paint)."""
        self.image = image
        self.setData(texture_data(image))

    def mvpMatrix(self) -> QtGui.QMatrix4x4:
        """From texels straight to normalized device coordinates (-1 to 1, y up), the
        image's lower left corner OVERLAY_MARGIN_PX above and right of the view's."""
        view = self.view()
        ratio = self.image.devicePixelRatio()
        width, height = view.width(), view.height()
        placement = QtGui.QMatrix4x4()
        placement.translate(-1.0 + 2.0 * OVERLAY_MARGIN_PX / width,
                            -1.0 + 2.0 * OVERLAY_MARGIN_PX / height, 0.0)
        placement.scale(2.0 / (width * ratio), 2.0 / (height * ratio), 1.0)
        return placement


class RigView(gl.GLViewWidget):
    """The rig in 3D, in one camera's frame (mm), drawn z up (`to_display`), seen from
    `distance_mm` on a dark ground; every item added through its methods, each of a
    `Kind` that the legend in the bottom left corner then names."""

    def __init__(self, distance_mm: float):
        super().__init__()
        self.setMinimumSize(*VIEW_MINIMUM_PX)
        self.setBackgroundColor(BACKGROUND)
        self.setCameraPosition(distance=distance_mm)
        self.legend: dict[Kind, str] = {}  # every kind drawn, its text, in drawing order
        self.legend_overlay: Overlay | None = None
        self.drawn: list = []  # every item added, each with its `kind`

    def add_grid(self, extent_mm: float, spacing_mm: float) -> None:
        """The horizontal plane through the frame's origin as a grid `extent_mm` wide of
        squares of `spacing_mm`: the scale, stated in the legend."""
        grid = gl.GLGridItem(size=QtGui.QVector3D(extent_mm, extent_mm, 1),
                             color=tuple(255 * c for c in GRID.colour))
        grid.setSpacing(spacing_mm, spacing_mm, 1)
        self._add(grid, GRID, self.tr("grid: squares of {spacing_mm:g} mm").format(
            spacing_mm=spacing_mm))

    def add_frame(self, frame: str, length_mm: float = FRAME_AXIS_MM,
                  tick_mm: float = FRAME_TICK_MM) -> None:
        """The axes of the view's frame (camera `frame`'s: X right, Y down, Z forward)
        from its origin, `length_mm` long, named X, Y, Z at their ends, with a dot every
        `tick_mm`: the scale, stated in the legend."""
        ends = length_mm * np.eye(3)
        origin = np.zeros(3)
        self._add(gl.GLLinePlotItem(pos=to_display([p for end in ends for p in (origin, end)]),
                                    mode="lines", color=FRAME.colour, width=2,
                                    antialias=True), FRAME,
                  self.tr("frame {frame}: X, Y, Z, {length_mm:g} mm, a dot every {tick_mm:g} "
                          "mm").format(frame=frame, length_mm=length_mm, tick_mm=tick_mm))
        steps = np.arange(tick_mm, length_mm, tick_mm)
        ticks = np.array([step * axis for axis in np.eye(3) for step in steps])
        self._add(gl.GLScatterPlotItem(pos=to_display(ticks), size=5, color=FRAME.colour),
                  FRAME)
        for name, end in zip("XYZ", ends, strict=True):
            self._name(name, end, FRAME)

    def add_turntable_axes(self, pan: Axis, tilt: Axis | None,
                           half_length_mm: float = TURNTABLE_AXIS_HALF_MM) -> None:
        """The turntable's pan axis and its tilt axis (None: a turntable without one) as
        calibrated in the view's frame (mm), each a named line (`add_axis`)."""
        self.add_axis(self.tr("pan axis"), pan, half_length_mm, PAN_AXIS)
        if tilt is not None:
            self.add_axis(self.tr("tilt axis"), tilt, half_length_mm, TILT_AXIS)

    def add_camera(self, name: str, pose: Pose, kind: Kind) -> None:
        """A camera at `pose` (x_frame = R x_camera + t, mm) as a frustum, named at its
        optical centre."""
        self._add(gl.GLLinePlotItem(pos=to_display(frustum_segments(pose)), mode="lines",
                                    color=kind.colour, width=2, antialias=True), kind)
        self._name(name, pose.t, kind)

    def add_axis(self, name: str, axis: Axis, half_length_mm: float, kind: Kind) -> None:
        """A rotation axis (the frame's, mm) as a line `half_length_mm` either side of
        its point nearest the origin, named at its end along its direction."""
        ends = np.array([axis.point_mm - half_length_mm * axis.direction,
                         axis.point_mm + half_length_mm * axis.direction])
        self._add(gl.GLLinePlotItem(pos=to_display(ends), color=kind.colour, width=3,
                                    antialias=True), kind)
        self._name(name, ends[1], kind)

    def add_path(self, points_mm: np.ndarray, kind: Kind) -> None:
        """A path (N, 3) of the frame's points (mm) as a thin line."""
        self._add(gl.GLLinePlotItem(pos=to_display(points_mm), color=kind.colour, width=1.5,
                                    antialias=True), kind)

    def add_points(self, names: list[str], points_mm: np.ndarray, kind: Kind) -> None:
        """Points (N, 3) of the frame (mm) as dots, each named."""
        points_mm = np.asarray(points_mm, float).reshape(-1, 3)
        self._add(gl.GLScatterPlotItem(pos=to_display(points_mm), size=12,
                                       color=kind.colour), kind)
        for name, point in zip(names, points_mm, strict=True):
            self._name(name, point, kind)

    def _name(self, text: str, point_mm, kind: Kind) -> None:
        """`text` by the frame's `point_mm`, in the kind's colour."""
        image = text_image(text, kind.colour, self.devicePixelRatioF())
        label = Billboard(image, to_display(point_mm), kind)
        self.drawn.append(label)
        self.addItem(label)

    def _add(self, item, kind: Kind, text: str | None = None) -> None:
        """`item` drawn, its kind in the legend (under `text`, else the kind's own)."""
        item.kind = kind
        self.drawn.append(item)
        self.addItem(item)
        if kind not in self.legend:
            self.legend[kind] = text or self.legend_text(kind)
            self._show_legend()

    def legend_text(self, kind: Kind) -> str:
        """What the legend calls a kind of item, in the application's language."""
        return {MAIN_CAMERA: self.tr("main camera"),
                AUX_CAMERA: self.tr("auxiliary cameras"),
                PAN_AXIS: self.tr("pan axis"),
                TILT_AXIS: self.tr("tilt axis"),
                PAN_PATH: self.tr("board's path about the pan axis"),
                TILT_PATH: self.tr("board's path about the tilt axis"),
                BOARD: self.tr("board at zero readings"),
                POSITION: self.tr("positions")}[kind]

    def _show_legend(self) -> None:
        """The legend overlay (made at the first kind), drawn again for the kinds drawn so
        far."""
        image = legend_image(list(self.legend.items()), self.devicePixelRatioF())
        if self.legend_overlay is None:
            self.legend_overlay = Overlay(image)
            self.addItem(self.legend_overlay)
        else:
            self.legend_overlay.show_image(image)


def label_axes(plot: pyqtgraph.PlotWidget, bottom: str, left: str) -> None:
    """A chart's axes labelled `bottom` and `left`, each naming its unit ("x (mm)"), the
    values shown in that very unit: pyqtgraph's SI prefix (a "(x0.001)" after the label,
    its ticks scaled) off. The chart is kept tall and wide enough for each label whole in
    any language (a label longer than its axis is cut)."""
    for side, text in (("bottom", bottom), ("left", left)):
        plot.getAxis(side).enableAutoSIPrefix(False)
        plot.setLabel(side, text)
    bottom_axis, left_axis = plot.getAxis("bottom"), plot.getAxis("left")
    plot.setMinimumWidth(max(plot.minimumWidth(), math.ceil(
        left_axis.minimumWidth() + bottom_axis.label.boundingRect().width()
        + AXIS_LABEL_ROOM_PX)))
    plot.setMinimumHeight(max(plot.minimumHeight(), math.ceil(
        bottom_axis.minimumHeight() + left_axis.label.boundingRect().width()
        + AXIS_LABEL_ROOM_PX)))


def legend_in_corner(plot: pyqtgraph.PlotWidget, right: bool, top: bool) -> None:
    """The chart's legend (made, if it has none) in one corner of its plot area, on a
    nearly opaque ground: the corner its data leaves free, so it hides none of it."""
    legend = plot.plotItem.legend or plot.addLegend()
    legend.setBrush(pyqtgraph.mkBrush(*CHART_LEGEND_GROUND))
    legend.setOffset((-CHART_LEGEND_MARGIN_PX if right else CHART_LEGEND_MARGIN_PX,
                      CHART_LEGEND_MARGIN_PX if top else -CHART_LEGEND_MARGIN_PX))


def turntable_axes_from_above(plot: pyqtgraph.PlotWidget, pan: Axis, tilt: Axis | None,
                              pan_name: str, tilt_name: str) -> None:
    """The turntable's axes on a chart of the frame's x, z plane (mm, seen from above):
    the tilt axis as a line TURNTABLE_AXIS_HALF_MM either side of its foot, the pan axis,
    which stands up out of the view, as a cross at its foot nearest the frame's origin;
    named in the chart's legend."""
    if tilt is not None:
        ends = np.array([tilt.point_mm - TURNTABLE_AXIS_HALF_MM * tilt.direction,
                         tilt.point_mm + TURNTABLE_AXIS_HALF_MM * tilt.direction])
        plot.plot(ends[:, 0], ends[:, 2], pen=pyqtgraph.mkPen("#27ae60", width=3),
                  name=tilt_name)
    foot = pan.foot(np.zeros(3))
    plot.plot([foot[0]], [foot[2]], pen=None, symbol="+", symbolSize=18,
              symbolPen=pyqtgraph.mkPen("#c0392b", width=3), name=pan_name)


def name_points(plot: pyqtgraph.PlotWidget, names: list[str], x, y, colour: str) -> None:
    """Each point (x, y) of a chart named beside it, in `colour`."""
    for name, px, py in zip(names, x, y, strict=True):
        label = pyqtgraph.TextItem(name, color=colour, anchor=(-0.15, 1.0))
        label.setPos(float(px), float(py))
        plot.addItem(label)
