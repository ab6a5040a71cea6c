"""A camera's intrinsics as calibrated: `cameras.NAME` of calibration.yaml.

Pixels have their origin at the centre of the top-left pixel (OpenCV); the distortion
coefficients are in OpenCV's order.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from core.calibration.covariance import NamedCovariance
from core.calibration.fields import Fields, with_rest
from core.calibration.section import Section, read_envelope
from core.errors import SchemaError
from core.geometry.camera import CameraModel
from core.messages import say

DISTORTION_COUNTS = (4, 5, 8, 12, 14)  # the coefficient counts OpenCV's models have
DISTORTION_PARAMETERS = ("k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3",
                         "s4", "tau_x", "tau_y")  # OpenCV's order, as a covariance names them


def read_camera_model(fields: Fields) -> CameraModel:
    """The pinhole model and distortion of a mapping with `image_size`, `camera_matrix`
    and `dist_coeffs`, checked (positive focal lengths, a distortion OpenCV has)."""
    k = fields.array("camera_matrix", (3, 3))
    d = fields.array("dist_coeffs").ravel()
    size = fields.array("image_size", (2,))
    if not np.all(np.isfinite(k)) or k[0, 0] <= 0 or k[1, 1] <= 0:
        raise SchemaError(say("camera_matrix must be a 3x3 matrix with positive focal lengths"),
                          fields.where)
    if d.size not in DISTORTION_COUNTS or not np.all(np.isfinite(d)):
        raise SchemaError(say("dist_coeffs must have 4, 5, 8, 12 or 14 numbers, not {count}",
                              count=d.size), fields.where)
    if np.any(size <= 0) or np.any(size != np.round(size)):
        raise SchemaError(say("image_size must be two positive whole numbers"), fields.where)
    return CameraModel(k, d, (int(size[0]), int(size[1])))


CORNER_SCALE = (0.1, 10.0)  # a corner's distance from the centre, with the distortion over
# without it: far beyond any lens (a wide angle's is some 0.7, a fisheye's under the
# rational model some 0.3)
_TERM_POWERS = (2, 4, 1, 1, 6, 2, 4, 6, 2, 4, 2, 4, 1, 1)  # of r, each coefficient's term


def implausibility(camera: str, model: CameraModel) -> str | None:
    """What makes intrinsics given for `camera` impossible, None when nothing does: a
    principal point outside the image by more than half its size (a crop of the sensor
    may put it a little outside, never that far), or a distortion that the image's own corners
    cannot be undistorted through (it turns back before them, or puts them more than
    CORNER_SCALE away from where the pinhole would). Such values (k1 = 1e6, cx = 99999)
    otherwise surface as a degenerate PnP far from their cause."""
    (fx, _, cx), (_, fy, cy) = model.camera_matrix[:2]
    width, height = model.image_size
    if not (-width / 2 <= cx <= 1.5 * width and -height / 2 <= cy <= 1.5 * height):
        return say("camera {camera}: its principal point ({cx:g}, {cy:g}) px is far outside "
                   "its {width} × {height} px image", camera=camera, cx=cx, cy=cy,
                   width=width, height=height)
    if not np.any(model.dist_coeffs):
        return None
    corners = np.array([[-0.5, -0.5], [width - 0.5, -0.5], [-0.5, height - 0.5],
                        [width - 0.5, height - 0.5]])
    for u, v in corners:
        seen = np.array([(u - cx) / fx, (v - cy) / fy])  # distorted, normalized
        reach = float(np.linalg.norm(seen))
        if reach == 0:
            continue
        ideal = np.geomspace(1e-4, CORNER_SCALE[1], 4000)[:, None] * seen  # from the centre out
        distorted = np.linalg.norm(model.distort_normalized(ideal), axis=1)
        beyond = np.flatnonzero(distorted >= reach)
        turned = np.flatnonzero(np.diff(distorted) <= 0)
        if turned.size and (not beyond.size or turned[0] < beyond[0]):
            return say("camera {camera}: its distortion ({coefficient}) turns back before "
                       "the image's corners: they cannot be undistorted",
                       camera=camera, coefficient=_strongest_term(model, reach))
        scale = reach / np.linalg.norm(ideal[beyond[0]]) if beyond.size else np.inf
        if not CORNER_SCALE[0] <= scale <= CORNER_SCALE[1]:
            return say("camera {camera}: its distortion ({coefficient}) puts the image's "
                       "corners {factor:.3g} times as far from the centre as the pinhole "
                       "would: a lens's are within {least:g} to {most:g}", camera=camera,
                       coefficient=_strongest_term(model, reach), factor=float(scale),
                       least=CORNER_SCALE[0], most=CORNER_SCALE[1])
    return None


def _strongest_term(model: CameraModel, radius: float) -> str:
    """"k1 = 1e+06": the coefficient whose term is largest at `radius` (normalized)."""
    powers = _TERM_POWERS[:model.dist_coeffs.size]
    terms = [abs(c) * radius ** power for c, power in zip(model.dist_coeffs, powers, strict=True)]
    strongest = int(np.argmax(terms))
    return f"{DISTORTION_PARAMETERS[strongest]} = {model.dist_coeffs[strongest]:g}"


def camera_model_document(model: CameraModel) -> dict:
    return {"image_size": list(model.image_size), "camera_matrix": model.camera_matrix,
            "dist_coeffs": model.dist_coeffs}


@dataclass(frozen=True, eq=False)
class Coverage:
    """How much of the image the views' points reached: a grid of cells (across, down),
    the fraction of cells with points, and the points in each cell (rows top to bottom;
    None when the file does not say)."""

    grid: tuple[int, int]
    covered_fraction: float
    counts: np.ndarray | None = None

    def map_rows(self) -> list[str]:
        """The grid as text, a row a line: '#' a cell with points, '.' one without."""
        if self.counts is None:
            return []
        return ["".join("#" if c else "." for c in row) for row in self.counts]


@dataclass(frozen=True, kw_only=True, eq=False)
class CameraIntrinsics(Section):
    """One camera's intrinsics with their one-sigma (px), the residuals of the
    calibration, and its views (per-view RMS, those rejected as outliers with their RMS
    when rejected, those the operator left out).

    `covariance`, when known, is the joint one of the parameters that were fitted: fx,
    fy, cx, cy (px; "f" instead of fx and fy when the aspect ratio was held: fy, with fx
    in its ratio) and the distortion coefficients (`DISTORTION_PARAMETERS`).
    `corner_noise_px`: the noise of the camera's points (px, one sigma per coordinate)
    that the joint adjustment estimated, by the kind of target and the frames' role
    ("chessboard intrinsics", "circles localize"): what a plan of new frames is predicted
    with (`core.planning`)."""

    name: str
    model: CameraModel
    distortion_model: str | None = None
    rms_px: float | None = None
    views_used: int | None = None
    focal_std_px: tuple[float, float] | None = None
    principal_point_std_px: tuple[float, float] | None = None
    dist_coeffs_std: np.ndarray | None = None
    fixed: tuple[str, ...] = ()
    per_view_rms_px: dict[str, float] = field(default_factory=dict)
    rejected_views: dict[str, float] = field(default_factory=dict)
    left_out_views: tuple[str, ...] = ()
    coverage: Coverage | None = None
    covariance: NamedCovariance | None = None
    corner_noise_px: dict[str, float] = field(default_factory=dict)

    @property
    def address(self) -> str:
        return f"cameras.{self.name}"

    @property
    def label(self) -> str:
        return say("the intrinsics of camera {camera}", camera=self.name)

    def spread(self) -> list[CameraModel]:
        """The camera moved by one sigma in each of its main intrinsic unknowns, for
        carrying their uncertainty into what is measured with it: the focal length (fx
        and fy together: they come from the same views and err together), cx, cy. Empty
        when the uncertainties are not known (intrinsics given by hand, or the truth)."""
        if self.focal_std_px is None or self.principal_point_std_px is None:
            return []
        (fx_std, fy_std), (cx_std, cy_std) = self.focal_std_px, self.principal_point_std_px

        def moved(changes: dict) -> CameraModel:
            k = self.model.camera_matrix.copy()
            for index, amount in changes.items():
                k[index] += amount
            return CameraModel(k, self.model.dist_coeffs, self.model.image_size)

        return [moved({(0, 0): fx_std, (1, 1): fy_std}), moved({(0, 2): cx_std}),
                moved({(1, 2): cy_std})]

    def to_document(self, folder: Path | None) -> dict:
        out = camera_model_document(self.model)
        for key, value in (("distortion_model", self.distortion_model),
                           ("rms_px", self.rms_px), ("views_used", self.views_used),
                           ("focal_std_px", self.focal_std_px),
                           ("principal_point_std_px", self.principal_point_std_px),
                           ("dist_coeffs_std", self.dist_coeffs_std)):
            if value is not None:
                out[key] = value
        if self.fixed or self.rms_px is not None:
            out["fixed"] = list(self.fixed)
        if self.per_view_rms_px or self.rms_px is not None:
            out["per_view_rms_px"] = dict(self.per_view_rms_px)
            out["rejected_views"] = dict(self.rejected_views)
        if self.left_out_views:
            out["left_out_views"] = list(self.left_out_views)
        if self.covariance is not None:
            out["covariance"] = self.covariance.to_document()
        if self.corner_noise_px:
            out["corner_noise_px"] = dict(self.corner_noise_px)
        if self.coverage is not None:
            out["coverage"] = {"grid": list(self.coverage.grid),
                               "covered_fraction": self.coverage.covered_fraction}
            if self.coverage.counts is not None:
                out["coverage"]["counts"] = self.coverage.counts
        return with_rest({**out, **self.envelope(folder)}, self.extra)

    @classmethod
    def from_fields(cls, name: str, fields: Fields, folder: Path | None) -> CameraIntrinsics:
        fields.mark_read("pose_in_reference")  # the rig's (core.calibration.rig)
        model = read_camera_model(fields)
        coverage = fields.sub("coverage")
        focal = fields.array("focal_std_px", (2,), None)
        centre = fields.array("principal_point_std_px", (2,), None)
        stds = fields.array("dist_coeffs_std", None, None)
        covariance = fields.sub("covariance")
        return cls(
            name=name, model=model, distortion_model=fields.text("distortion_model", None),
            rms_px=fields.number("rms_px", None), views_used=fields.integer("views_used", None),
            focal_std_px=None if focal is None else tuple(focal),
            principal_point_std_px=None if centre is None else tuple(centre),
            dist_coeffs_std=None if stds is None else stds.ravel(),
            fixed=fields.texts("fixed", ()),
            per_view_rms_px=fields.numbers_by_name("per_view_rms_px"),
            rejected_views=fields.numbers_by_name("rejected_views"),
            left_out_views=fields.texts("left_out_views", ()),
            coverage=None if coverage is None else _coverage(coverage),
            covariance=None if covariance is None else NamedCovariance.from_fields(covariance),
            corner_noise_px=fields.numbers_by_name("corner_noise_px"),
            **read_envelope(fields, folder), extra=fields.rest())


def _coverage(fields: Fields) -> Coverage:
    grid = tuple(int(v) for v in fields.array("grid", (2,)))
    counts = fields.array("counts", (grid[1], grid[0]), None)
    return Coverage(grid, fields.number("covered_fraction"),
                    None if counts is None else counts.astype(int))
