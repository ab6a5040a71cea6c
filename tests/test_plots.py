"""The wizards' 3D views and charts (app/gui/plots.py), offscreen: a camera's frustum (apex
at its optical centre, opening along its +z, mm), text as a texture that holds the text
and faces the viewer one texel a pixel, the legend naming every kind of item drawn (in
the axes and localization wizards' views of the simulated rig too), and the charts in
plain units (no SI prefix), their labels whole in English and in Chinese."""

from __future__ import annotations

import numpy as np
import pytest

from app.gui import i18n, plots
from app.gui.qt import QtCore, QtGui, pyqtgraph
from core.geometry.kinematics import Axis, Pose, rotation_about


@pytest.fixture
def devices():
    """The simulated rig's devices (its twin under `.rig`), closed after the test."""
    from core.acquisition.hardware import simulated_hardware
    from devices.rig_devices import connect

    devices = connect(simulated_hardware())
    yield devices
    devices.close()


@pytest.fixture
def chinese(qapp):
    """zh_CN installed for one test, English again after it."""
    yield i18n.install_translators("zh_CN", qapp)
    i18n.remove_translators(qapp)


def _ndc(matrix: QtGui.QMatrix4x4, x: float, y: float, z: float = 0.0) -> np.ndarray:
    """Normalized device coordinates (x, y) of a point through a projection matrix."""
    clip = matrix.map(QtGui.QVector4D(x, y, z, 1.0))
    return np.array([clip.x(), clip.y()]) / clip.w()


def _painted(view: plots.RigView) -> plots.RigView:
    """`view` sized and with the projection and camera of a paint, as painting sets them
    (no OpenGL needed)."""
    view.resize(640, 480)
    view.setProjection(view.getViewport(), view.getViewport())
    view.setModelview()
    return view


# --- the frustum -----------------------------------------------------------------------

def test_a_frustum_has_its_apex_at_the_camera_and_opens_along_its_z():
    turn = rotation_about(np.array([0.3, -1.0, 0.2]) / np.linalg.norm([0.3, -1.0, 0.2]),
                          np.radians(70))
    pose = Pose(turn, [120.0, -40.0, 900.0])  # x_world = R x_camera + t, mm
    segments = plots.frustum_segments(pose, depth_mm=200.0)
    assert segments.shape == (20, 3)
    forward, down = turn[:, 2], turn[:, 1]  # the camera's +z and +y in the world
    ends = {tuple(np.round(p, 6)) for p in segments}
    apex = tuple(np.round(pose.t, 6))
    assert apex in ends
    # four edges from the apex, every other point 200 mm ahead of it along the camera's z
    from_apex = [pair for pair in segments.reshape(-1, 2, 3)
                 if np.allclose(pair[0], pose.t) or np.allclose(pair[1], pose.t)]
    assert len(from_apex) == 4
    others = np.array([p for p in segments if not np.allclose(p, pose.t)])
    assert np.allclose((others - pose.t) @ forward, 200.0)
    base = np.array([pair[1] for pair in from_apex])
    assert np.allclose(base.mean(axis=0), pose.t + 200.0 * forward)
    across = (base - pose.t) @ turn[:, 0]
    assert np.allclose(np.abs(across), 0.4 * 200.0)  # 4:3, as an image
    assert np.allclose(np.abs((base - pose.t) @ down), 0.3 * 200.0)
    # the triangle on top points the image's up: the camera's -y
    peak = others[np.argmin(others @ down)]
    assert (peak - base.mean(axis=0)) @ down < -0.3 * 200.0


def test_a_camera_in_the_view_is_its_frustum_in_display_coordinates(qapp):
    view = plots.RigView(4000.0)
    pose = Pose(np.eye(3), [0.0, -250.0, 1000.0])  # 250 mm up, 1 m ahead; looking forward
    view.add_camera("aux3", pose, plots.AUX_CAMERA)
    [frustum] = [item for item in view.drawn if not isinstance(item, plots.Billboard)]
    assert np.allclose(frustum.pos, plots.to_display(plots.frustum_segments(pose)))
    assert np.allclose(frustum.pos[0], [0.0, 1000.0, 250.0])  # x, z forward, up
    assert np.all(frustum.pos[:, 1] >= 1000.0)  # opening forward: the view's +y
    [name] = [item for item in view.drawn if isinstance(item, plots.Billboard)]
    assert np.allclose(name.position, [0.0, 1000.0, 250.0])


# --- the text --------------------------------------------------------------------------

def _text_pixels(data: np.ndarray, colour) -> int:
    """How many texels are near `colour` (RGBA, 0 to 1) and opaque."""
    rgb = np.array(colour[:3]) * 255
    near = np.abs(data[..., :3].astype(float) - rgb).max(axis=-1) < 60
    return int(np.count_nonzero(near & (data[..., 3] > 200)))


@pytest.mark.parametrize("text", ["aux1", "辅助相机"])
def test_a_billboard_holds_the_pixels_of_its_text(qapp, text):
    colour = plots.AUX_CAMERA.colour
    image = plots.text_image(text, colour, 1.0)
    label = plots.Billboard(image, [0.0, 0.0, 0.0], plots.AUX_CAMERA)
    assert label.data.shape == (image.width(), image.height(), 4)
    assert label.data.dtype == np.uint8
    assert _text_pixels(label.data, colour) > 20
    assert _text_pixels(plots.texture_data(plots.text_image("", colour, 1.0)), colour) == 0
    longer = plots.text_image(text + text, colour, 1.0)
    assert longer.width() > image.width() + 10
    sharp = plots.text_image(text, colour, 2.0)  # a high-density screen: twice the pixels
    assert abs(sharp.width() - 2 * image.width()) <= 2


def test_a_texture_has_the_image_upright(qapp):
    image = QtGui.QImage(5, 3, QtGui.QImage.Format_RGBA8888)
    image.fill(QtGui.QColor(0, 0, 255))
    for x in range(5):
        image.setPixelColor(x, 0, QtGui.QColor(255, 0, 0))  # the top row
    data = plots.texture_data(image)
    assert data.shape == (5, 3, 4)
    assert np.all(data[:, 2, :3] == [255, 0, 0])  # the texture's y up: last is top
    assert np.all(data[:, 0, :3] == [0, 0, 255])


def test_a_billboard_faces_the_viewer_one_texel_a_pixel_beside_its_point(qapp):
    view = _painted(plots.RigView(4000.0))
    view.add_points(["P01"], [[300.0, -100.0, 1200.0]], plots.POSITION)
    [label] = [item for item in view.drawn if isinstance(item, plots.Billboard)]
    mvp = label.mvpMatrix()
    point = _ndc(view.currentProjection() * view.currentModelView(), *label.position)
    pixel = np.array([2.0 / view.width(), 2.0 / view.height()])  # one pixel in NDC
    corner = _ndc(mvp, 0.0, 0.0)
    assert np.allclose(corner - point, np.array(plots.LABEL_OFFSET_PX) * pixel, atol=1e-4)
    width, height = label.data.shape[:2]
    assert np.allclose(_ndc(mvp, width, 0.0) - corner, [width * pixel[0], 0.0], atol=1e-4)
    assert np.allclose(_ndc(mvp, 0.0, height) - corner, [0.0, height * pixel[1]], atol=1e-4)
    view.setCameraPosition(distance=8000.0)  # farther: the text keeps its size
    view.setModelview()
    view.setProjection(view.getViewport(), view.getViewport())
    mvp = label.mvpMatrix()
    assert np.allclose(_ndc(mvp, width, 0.0) - _ndc(mvp, 0.0, 0.0), [width * pixel[0], 0.0],
                       atol=1e-4)


def test_the_legend_sits_in_the_bottom_left_corner_one_texel_a_pixel(qapp):
    view = _painted(plots.RigView(4000.0))  # 640 x 480 pixels
    view.add_grid(3000.0, 250.0)
    overlay = view.legend_overlay
    mvp = overlay.mvpMatrix()
    width, height = overlay.data.shape[:2]
    margin = plots.OVERLAY_MARGIN_PX
    assert np.allclose(_ndc(mvp, 0.0, 0.0), [-1 + 2 * margin / 640, -1 + 2 * margin / 480])
    assert np.allclose(_ndc(mvp, width, height), [-1 + 2 * (margin + width) / 640,
                                                  -1 + 2 * (margin + height) / 480])


# --- the legend ------------------------------------------------------------------------

def _kinds_drawn(view: plots.RigView) -> set:
    return {item.kind for item in view.drawn}


def test_the_legend_lists_every_kind_of_item_drawn(qapp):
    from app.gui.widgets import view_3d

    view = view_3d("main", extent_mm=3000.0, spacing_mm=250.0)
    assert list(view.legend.values()) == [  # the scale
        "grid: squares of 250 mm", "frame main: X, Y, Z, 800 mm, a dot every 100 mm"]
    view.add_camera("main", Pose.identity(), plots.MAIN_CAMERA)
    view.add_camera("aux1", Pose(np.eye(3), [0, -250, -1000]), plots.AUX_CAMERA)
    view.add_camera("aux2", Pose(np.eye(3), [1000, -250, 0]), plots.AUX_CAMERA)
    view.add_axis("pan axis", Axis([0, -1, 0], [0, 0, -80]), 600.0, plots.PAN_AXIS)
    view.add_points(["P01", "P02"], [[0, 0, 2000], [500, 0, 2000]], plots.POSITION)
    assert set(view.legend) == _kinds_drawn(view) == {
        plots.GRID, plots.FRAME, plots.MAIN_CAMERA, plots.AUX_CAMERA, plots.PAN_AXIS,
        plots.POSITION}
    assert list(view.legend.values()) == ["grid: squares of 250 mm",
                                          "frame main: X, Y, Z, 800 mm, a dot every 100 mm",
                                          "main camera", "auxiliary cameras", "pan axis",
                                          "positions"]
    # one row each in the overlay, and the overlay is the one in the view
    assert view.legend_overlay in view.items
    assert sum(isinstance(item, plots.Overlay) for item in view.items) == 1
    one_row = plots.legend_image([(plots.GRID, "grid")], 1.0).height()
    six_rows = view.legend_overlay.image.height()
    assert six_rows > 5 * (one_row - 2 * plots.LABEL_PADDING_PX)
    names = [item for item in view.drawn if isinstance(item, plots.Billboard)]
    assert len(names) == 9  # X, Y, Z, main, aux1, aux2, the pan axis, P01, P02


def test_a_3d_view_draws_its_frame_s_axes_named_with_ticks_in_mm(qapp):
    from app.gui.widgets import view_3d

    view = view_3d("aux1")
    lines = [item for item in view.drawn if item.kind is plots.FRAME
             and isinstance(item, pyqtgraph.opengl.GLLinePlotItem)]
    [line] = lines
    ends = 800.0 * np.eye(3)  # X right, Y down, Z forward of aux1, mm
    assert np.allclose(line.pos, plots.to_display([p for end in ends for p in (np.zeros(3),
                                                                                end)]))
    [ticks] = [item for item in view.drawn if item.kind is plots.FRAME
               and isinstance(item, pyqtgraph.opengl.GLScatterPlotItem)]
    steps = np.arange(100.0, 800.0, 100.0)
    assert np.allclose(ticks.pos, plots.to_display([s * a for a in np.eye(3) for s in steps]))
    names = {tuple(item.position): item for item in view.drawn
             if isinstance(item, plots.Billboard) and item.kind is plots.FRAME}
    assert set(names) == {tuple(plots.to_display(end)) for end in ends}
    for letter, end in zip("XYZ", ends, strict=True):  # each end named by its letter
        expected = plots.texture_data(plots.text_image(letter, plots.FRAME.colour,
                                                       view.devicePixelRatioF()))
        assert np.array_equal(names[tuple(plots.to_display(end))].data, expected)
    assert view.legend[plots.FRAME] == "frame aux1: X, Y, Z, 800 mm, a dot every 100 mm"
    assert (view.minimumWidth(), view.minimumHeight()) == plots.VIEW_MINIMUM_PX


def test_the_legend_draws_each_kind_in_its_colour(qapp):
    entries = [(plots.PAN_AXIS, "pan axis"), (plots.TILT_AXIS, "tilt axis")]
    data = plots.texture_data(plots.legend_image(entries, 1.0))
    height = data.shape[1]
    top, bottom = data[:, height // 2:], data[:, :height // 2]  # y up: the first row on top
    assert _text_pixels(top, plots.PAN_AXIS.colour) > 5
    assert _text_pixels(bottom, plots.TILT_AXIS.colour) > 5
    assert _text_pixels(top, plots.TILT_AXIS.colour) == 0


def _twin_axes_calibration(twin):
    """The calibration the axes wizard shows, of the twin's true values: the auxiliary
    cameras in aux1, the main camera registered in it, the axes in the main frame with
    the turntable board's centre at zero readings."""
    from core.calibration.document import Calibration
    from core.calibration.provenance import Provenance
    from core.calibration.rig import Registration, RigSection
    from core.calibration.turntable import AxesInFrame, AxisEstimate, TurntableSection
    from core.geometry.estimates import CameraPose

    into_reference = twin.camera_in_world("aux1").inverse()
    zero = np.zeros((6, 6))
    poses = {name: CameraPose(twin.camera_in_world(name).then(into_reference), zero)
             for name in ("aux2", "aux3", "aux4")}
    board = twin.targets["board"]
    centre = twin.board_in_world("board").apply(board.target.object_points().mean(axis=0))
    table = twin.turntable

    def made() -> dict:
        return {"provenance": Provenance.new("the twin's truth", simulated=True)}

    return Calibration().with_results([
        RigSection(reference="aux1", cameras=poses, **made()),
        Registration(reference="aux1", main=CameraPose(
            twin.camera_in_world("main").then(into_reference), zero), **made()),
        TurntableSection(axes=AxesInFrame("main", AxisEstimate(table.pan),
                                          AxisEstimate(table.tilt), centre), **made())])


def test_the_axes_wizard_draws_every_camera_where_it_stands(qapp, devices, tmp_path,
                                                            monkeypatch):
    from app.gui.wizards import axes

    monkeypatch.setattr(axes, "opengl_available", lambda: True)
    page = axes.ResultsPage(tmp_path)
    page._draw(_twin_axes_calibration(devices.rig))
    view = page.view
    assert isinstance(view, plots.RigView)
    cameras = (plots.MAIN_CAMERA, plots.AUX_CAMERA)
    apexes = [item.pos[0] for item in view.drawn  # each frustum's first point
              if item.kind in cameras and not isinstance(item, plots.Billboard)]
    truth = [plots.to_display(devices.rig.camera_in_world(name).t)
             for name in ("aux1", "aux2", "aux3", "aux4", "main")]
    assert len(apexes) == 5
    assert all(np.linalg.norm(np.array(apexes) - point, axis=1).min() < 1e-3 for point in truth)
    names = [item for item in view.drawn
             if isinstance(item, plots.Billboard) and item.kind is plots.AUX_CAMERA]
    assert len(names) == 4
    assert set(view.legend) == _kinds_drawn(view) == {
        plots.GRID, plots.FRAME, plots.MAIN_CAMERA, plots.AUX_CAMERA, plots.PAN_AXIS,
        plots.TILT_AXIS, plots.PAN_PATH, plots.TILT_PATH, plots.BOARD}
    assert view.legend[plots.FRAME].startswith("frame main: ")
    assert page.notice.text() == ""


def _axis_lines(view) -> dict:
    """The turntable axes' lines a view draws, by kind: each its two ends (display)."""
    return {item.kind: item.pos for item in view.drawn
            if item.kind in (plots.PAN_AXIS, plots.TILT_AXIS)
            and not isinstance(item, plots.Billboard)}


def test_the_localization_view_names_the_positions_the_main_camera_and_the_axes(
        qapp, devices, tmp_path, monkeypatch):
    """The positions page's view, of the project's calibration: the turntable's axes that
    located the positions drawn as the axes wizard draws them."""
    from app.gui.wizards import axes, localize
    from core.calibration.document import save_calibration

    monkeypatch.setattr(localize, "opengl_available", lambda: True)
    monkeypatch.setattr(axes, "opengl_available", lambda: True)
    calibration = _twin_axes_calibration(devices.rig)
    save_calibration(tmp_path / "calibration.yaml", calibration)
    page = localize.PositionsPage(tmp_path)
    xyz = np.array([[400.0, -50.0, 1500.0], [-700.0, 20.0, -900.0]])
    page.positions = {"P01": None, "P02": None}  # their names: all the view reads of them
    page._draw(xyz)
    view = page.view
    assert set(view.legend) == _kinds_drawn(view) == {
        plots.GRID, plots.FRAME, plots.MAIN_CAMERA, plots.POSITION, plots.PAN_AXIS,
        plots.TILT_AXIS}
    labels = {tuple(item.position) for item in view.drawn
              if isinstance(item, plots.Billboard) and item.kind in (plots.MAIN_CAMERA,
                                                                     plots.POSITION)}
    assert labels == {tuple(plots.to_display(p)) for p in [np.zeros(3), *xyz]}
    table = calibration.turntable.axes
    lines = _axis_lines(view)
    for kind, axis in ((plots.PAN_AXIS, table.pan.axis), (plots.TILT_AXIS, table.tilt.axis)):
        ends = plots.to_display([axis.point_mm - 600.0 * axis.direction,
                                 axis.point_mm + 600.0 * axis.direction])
        assert np.allclose(lines[kind], ends, atol=1e-3)  # float32 in the view
    wizard_page = axes.ResultsPage(tmp_path)  # the axes wizard draws the same lines
    wizard_page._draw(calibration)
    assert all(np.allclose(_axis_lines(wizard_page.view)[kind], line)
               for kind, line in lines.items())


def _chart_curves(plot) -> dict:
    """A chart's curves with a legend entry, by name: their points (x, z in mm)."""
    return {item.name(): np.column_stack(item.getData()) for item in plot.plotItem.listDataItems()
            if item.name()}


def test_without_opengl_the_localization_chart_shows_the_axes_as_the_axes_wizard_does(
        qapp, devices, tmp_path, monkeypatch):
    """From above (no OpenGL): the positions, the main camera and the turntable's axes
    that located them (the tilt axis a line, the pan axis a cross at its foot), where
    the axes wizard's chart has them; the localization chart had no axes."""
    from app.gui.wizards import axes, localize
    from core.calibration.document import save_calibration

    monkeypatch.setattr(localize, "opengl_available", lambda: False)
    monkeypatch.setattr(axes, "opengl_available", lambda: False)
    calibration = _twin_axes_calibration(devices.rig)
    save_calibration(tmp_path / "calibration.yaml", calibration)
    page = localize.PositionsPage(tmp_path)
    page.positions = {"P01": None, "P02": None}
    page._draw(np.array([[400.0, -50.0, 1500.0], [-700.0, 20.0, -900.0]]))
    curves = _chart_curves(page.view)
    assert set(curves) == {"positions", "main camera", "pan axis", "tilt axis"}
    table = calibration.turntable.axes
    assert np.allclose(curves["pan axis"], table.pan.axis.foot(np.zeros(3))[[0, 2]])
    tilt = table.tilt.axis
    assert np.allclose(curves["tilt axis"], [(tilt.point_mm - 600 * tilt.direction)[[0, 2]],
                                             (tilt.point_mm + 600 * tilt.direction)[[0, 2]]])
    wizard_page = axes.ResultsPage(tmp_path)
    wizard_page._draw(calibration)
    drawn = _chart_curves(wizard_page.view)
    assert all(np.allclose(drawn[name], curves[name]) for name in ("pan axis", "tilt axis"))


def test_the_axes_result_view_keeps_its_height_with_every_name_whole(window, qtbot, devices,
                                                                     tmp_path, monkeypatch):
    """The axes wizard's results as they first come, with the four cameras' images, a
    long summary and warnings: the 3D view at least VIEW_MINIMUM_PX, in the wizard's own
    size, and the legend and every name inside it."""
    import cv2

    from app.gui.widgets import show_warnings
    from app.gui.wizards import axes

    monkeypatch.setattr(axes, "opengl_available", lambda: True)
    wizard = window.open_axes()
    page = wizard.page(2)
    image = tmp_path / "aux.png"
    cv2.imwrite(str(image), np.full((1025, 1224), 128, np.uint8))

    def shown() -> None:  # what initializePage shows, of the twin's true axes
        for name in axes.AUX:
            page.views.show_image(name, image)
        page.summary.setText(" ".join(["Pan axis ± 0.0031° and ± 0.012 mm, tilt axis ± "
                                       "0.0040° and ± 0.018 mm (in main)."] * 4))
        show_warnings(page.warnings, [f"aux2/pan-{k:03d}.png: the target was not found"
                                      for k in range(5)], lambda _: None)
        page._draw(_twin_axes_calibration(devices.rig))
        page.written.setText("Written to calibration.yaml")

    monkeypatch.setattr(page, "initializePage", shown)
    size = wizard.size()
    wizard.setStartId(2)
    wizard.restart()
    qtbot.waitUntil(lambda: page.view is not None and page.view.isVisible())
    QtCore.QCoreApplication.processEvents()
    view = page.view
    assert view.height() >= plots.VIEW_MINIMUM_PX[1] and view.width() >= plots.VIEW_MINIMUM_PX[0]
    assert wizard.size() == size  # in the wizard as it opens
    view.setProjection(view.getViewport(), view.getViewport())
    view.setModelview()
    for label in [item for item in view.drawn if isinstance(item, plots.Billboard)]:
        width, height = label.data.shape[:2]
        corners = [_ndc(label.mvpMatrix(), x, y) for x in (0, width) for y in (0, height)]
        assert np.all(np.abs(corners) <= 1.0), label.kind  # whole, inside the view
    legend = view.legend_overlay
    top = _ndc(legend.mvpMatrix(), 0.0, legend.data.shape[1])[1]
    assert top <= 1.0
    wizard.done(0)


# --- the charts ------------------------------------------------------------------------

def _shown(plot, qtbot, x, y):
    """`plot` with data (x, y), shown and laid out, its axes' ranges those of the data."""
    qtbot.addWidget(plot)
    plot.plot(x, y)
    plot.resize(420, 320)
    plot.show()
    qtbot.waitExposed(plot)
    QtCore.QCoreApplication.processEvents()
    return plot


def test_pyqtgraph_alone_would_scale_a_chart_by_an_si_prefix(qapp, qtbot):
    plot = pyqtgraph.PlotWidget()
    plot.setLabel("left", "RMS error (px)")
    _shown(plot, qtbot, [0, 1, 2], [0.008, 0.012, 0.009])
    assert "(x0.001)" in plot.getAxis("left").labelString()  # what label_axes removes


def test_a_chart_states_its_values_in_the_unit_of_its_label(qapp, qtbot):
    plot = pyqtgraph.PlotWidget()
    plots.label_axes(plot, "view", "RMS error (px)")
    _shown(plot, qtbot, [0, 1, 2], [0.008, 0.012, 0.009])
    left = plot.getAxis("left")
    assert not left.autoSIPrefix and not plot.getAxis("bottom").autoSIPrefix
    assert left.autoSIPrefixScale == 1.0
    assert "RMS error (px)" in left.labelString() and "(x" not in left.labelString()
    ticks = [value for level in left.tickValues(*left.range, 300) for value in level[1]]
    assert ticks and max(ticks) < 0.02  # the values themselves, in px
    assert left.label.boundingRect().width() + plots.AXIS_LABEL_ROOM_PX <= plot.height()


def _label_fits(plot) -> bool:
    """Whether both axis labels of a chart are whole at its smallest."""
    bottom, left = plot.getAxis("bottom"), plot.getAxis("left")
    return (plot.minimumHeight() >= bottom.minimumHeight() + left.label.boundingRect().width()
            and plot.minimumWidth() >= left.minimumWidth() + bottom.label.boundingRect().width())


def _wizard_charts(tmp_path, devices) -> dict:
    """The intrinsics and offset wizards' result charts, built as the wizards build them."""
    from app.gui.wizards.intrinsics import ResultsPage
    from app.gui.wizards.offset import ResultPage

    pool = QtCore.QThreadPool()
    intrinsics = ResultsPage(tmp_path, pool)
    offset = ResultPage(tmp_path, pool, devices)
    return {"intrinsics": (intrinsics, intrinsics.plot), "offset move": (offset, offset.plot),
            "offset verification": (offset, offset.verification)}


def test_the_wizards_charts_in_plain_units_with_their_labels_whole(qapp, devices, tmp_path):
    charts = _wizard_charts(tmp_path, devices)
    units = {"intrinsics": "(px)", "offset move": "(mm)", "offset verification": "(mm)"}
    for name, (_page, plot) in charts.items():
        left = plot.getAxis("left")
        assert not left.autoSIPrefix and not plot.getAxis("bottom").autoSIPrefix, name
        assert units[name] in left.labelString(), name
        assert _label_fits(plot), name


def test_the_wizards_charts_in_chinese_with_their_labels_whole(chinese, devices, tmp_path):
    charts = _wizard_charts(tmp_path, devices)
    assert "误差" in charts["intrinsics"][1].getAxis("left").labelString()
    for name, (_page, plot) in charts.items():
        assert not plot.getAxis("left").autoSIPrefix, name
        assert _label_fits(plot), name
