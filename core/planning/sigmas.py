"""The one-sigmas a calibration file writes, by name: what a plan predicts and what a
calibration of the plan's images achieved, read the same way so that they compare.

Names (units in the last word):
- ``intrinsics.CAMERA.fx`` (fy, cx, cy), px;
- ``rig.CAMERA.rotation_deg``, ``rig.CAMERA.translation_mm``: an auxiliary camera in
  the reference camera, the pose's total angle and translation length
  (`core.geometry.estimates.CameraPose`); ``registration.main.*`` the main camera so;
- ``axes.pan.direction_deg``, ``axes.pan.position_mm`` (and tilt): the axes in the
  turntable section's frame (main), each the RMS length of its error across the axis;
  ``axes_in_reference.*`` in the reference camera's; ``axes.skew_deg``,
  ``axes.miss_mm``;
- ``offset.distance_mm``, ``offset.azimuth_deg``, ``offset.after_move_mm``;
- ``positions.NAME_mm``: a localized position's RMS length of error in 3-D.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.calibration.document import Calibration


@dataclass(frozen=True)
class Sigma:
    """One figure's one-sigma `value` in `unit`, and the figure's own value (for a
    relative requirement: a focal length in parts per million)."""

    name: str
    value: float
    unit: str
    figure: float | None = None


def sigmas(calibration: Calibration) -> dict[str, Sigma]:
    """Every one-sigma the calibration holds, by name (see the module); a figure written
    without one is left out."""
    out: dict[str, Sigma] = {}

    def put(name: str, value, unit: str, figure=None) -> None:
        if value is not None:
            out[name] = Sigma(name, float(value), unit,
                              None if figure is None else float(figure))

    for camera, intrinsics in calibration.cameras.items():
        k = intrinsics.model.camera_matrix
        for stds, names, places in ((intrinsics.focal_std_px, ("fx", "fy"), ((0, 0), (1, 1))),
                                    (intrinsics.principal_point_std_px, ("cx", "cy"),
                                     ((0, 2), (1, 2)))):
            for std, name, place in zip(stds or (None, None), names, places, strict=True):
                put(f"intrinsics.{camera}.{name}", std, "px", k[place])
    placed = dict(calibration.rig.cameras) if calibration.rig else {}
    for camera, pose in placed.items():
        put(f"rig.{camera}.rotation_deg", pose.rotation_std_deg, "deg")
        put(f"rig.{camera}.translation_mm", pose.translation_std_mm, "mm")
    if calibration.registration is not None:
        main = calibration.registration.main
        put("registration.main.rotation_deg", main.rotation_std_deg, "deg")
        put("registration.main.translation_mm", main.translation_std_mm, "mm")
    table = calibration.turntable
    if table is not None:
        for prefix, axes in (("axes", table.axes), ("axes_in_reference", table.in_reference)):
            if axes is None or (prefix == "axes_in_reference" and axes is table.axes):
                continue
            for name, estimate in (("pan", axes.pan), ("tilt", axes.tilt)):
                if estimate is not None:
                    put(f"{prefix}.{name}.direction_deg", estimate.direction_std_deg, "deg")
                    put(f"{prefix}.{name}.position_mm", estimate.point_std_mm, "mm")
        put("axes.skew_deg", table.skew_std_deg, "deg")
        put("axes.miss_mm", table.miss_distance_std_mm, "mm")
    offset = calibration.offset
    if offset is not None:
        put("offset.distance_mm", offset.figures.distance_std_mm, "mm",
            offset.figures.distance_mm)
        put("offset.azimuth_deg", offset.figures.azimuth_std_deg, "deg")
        if offset.verification is not None:
            put("offset.after_move_mm", offset.verification.distance_std_mm, "mm")
    if calibration.localization is not None:
        for name, position in calibration.localization.positions.items():
            put(f"positions.{name}_mm", position.radial_std_mm, "mm")
    return out
