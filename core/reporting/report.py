"""The calibration report: one self-contained HTML page of a calibration file, for the lab
notebook (`rotvis report`).

The page says which file it shows, when the calibration was made and whether it came
from simulated images, then gives every step the file holds (intrinsics, rig and
registration, axes, offset, localization) with its figures as value ± one sigma in
their units, its diagnostics, and small inline SVG charts: the per-view RMS with the
rejected views in red, the turntable's angle error over each sweep with its σ. Steps
the file lacks are left out; keys this version does not lay out are listed, as
written, under "Other keys" rather than dropped, and a section whose layout is not the
one rotvis writes is shown as written. The page loads nothing and runs no script (the
CSS and the charts are inline), so it prints and archives as one file. Every string
that comes from the file is HTML-escaped.
"""

from __future__ import annotations

import html
import math
import os
import string

import numpy as np

from core import __version__
from core.files import write_atomically

# OpenCV's order of distortion coefficients (FORMATS.md section 3: dist_coeffs)
DIST_NAMES = ("k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4",
              "τx", "τy")
POSE_PARAMETERS = ("rx", "ry", "rz", "tx", "ty", "tz")  # a pose's covariance: rad, then mm
HEADER_KEYS = ("rotvis_calibration", "created", "software", "simulated")
CHART_SIZE = (640, 200)  # px of the SVG's viewBox; it scales to the page's width
CHART_MARGINS = (60, 14, 12, 34)  # left, right, top, bottom, px
BAR_COLOUR, FLAGGED_COLOUR = "#4a6fa5", "#c0392b"
LAYOUT_ERRORS = (KeyError, IndexError, TypeError, ValueError, AttributeError)

_PAGE = string.Template("""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>$title</title>
<style>
$style
</style>
</head>
<body>
$body
</body>
</html>
""")

_STYLE = """\
body { font: 14px/1.45 system-ui, "Segoe UI", Roboto, Helvetica, Arial, sans-serif;
       color: #222; max-width: 62em; margin: 2em auto; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: .3em; }
h2 { border-bottom: 2px solid #446; padding-bottom: .1em; margin-top: 2em; }
h3 { margin: 1.2em 0 .3em; }
table { border-collapse: collapse; margin: .4em 0 1em; }
th, td { border: 1px solid #ccc; padding: .15em .5em; text-align: left; vertical-align: top;
         font-variant-numeric: tabular-nums; }
th { background: #eef0f6; font-weight: 600; }
table.matrix td { border: none; text-align: right; padding: 0 .4em; }
table.matrix { border-left: 1px solid #666; border-right: 1px solid #666; }
.simulated { background: #fff3cd; border: 1px solid #d9a400; padding: .5em 1em;
             font-weight: 600; }
.flagged { color: #c0392b; }
.note { color: #555; font-size: .92em; }
.result { font-weight: 600; }
figure { margin: .5em 0 1em; }
figcaption { font-size: .9em; color: #555; }
svg { max-width: 100%; height: auto; font-family: inherit; }
ol.views { columns: 3; column-gap: 2em; font-size: .85em; }
nav ul { columns: 2; }
@page { margin: 15mm; }
@media print {
  body { max-width: none; margin: 0; font-size: 10.5px; }
  h2 { break-after: avoid; }
  table, figure { break-inside: avoid; }
  nav { display: none; }
}"""


def calibration_report(doc: dict, source: str, comparison: list[dict] | None = None) -> str:
    """The HTML page of calibration document `doc` (as `load_calibration` returns it).

    `source` names the file it came from; `comparison` is the measured against the
    reference distances of the localized positions (rows of `reference_comparison`:
    from, to, reference_mm, measured_mm, error_mm, std_mm), shown with the positions.
    """
    reader = _Reader()
    top = reader.entries(doc, "")
    top.mark(*HEADER_KEYS)
    cameras = top.sub("cameras")
    camera_entries = ({name: entry for name in cameras.mapping
                       if (entry := cameras.sub(name)) is not None} if cameras else {})
    sections: list[tuple[str, str, str]] = []  # anchor, title, body
    with_intrinsics = {n: c for n, c in camera_entries.items() if "camera_matrix" in c}
    if with_intrinsics:
        sections.append(("intrinsics", "Camera intrinsics", "\n".join(
            f"<h3>Camera {_e(name)}</h3>\n" + reader.guarded(
                {f"cameras.{name}": entry.mapping}, _camera_block, name, entry)
            for name, entry in with_intrinsics.items())))
    rig_parts = {key: doc[key] for key in ("rig_reference", "rig", "main_in_reference")
                 if key in doc}
    rig_parts.update({f"cameras.{name}.pose_in_reference": entry.mapping["pose_in_reference"]
                      for name, entry in camera_entries.items() if "pose_in_reference" in entry})
    if rig_parts:
        sections.append(("rig", "Auxiliary cameras' rig and the main camera's registration",
                         reader.guarded(rig_parts, _rig_section, top, camera_entries)))
    for key, anchor, title, render in (
            ("turntable", "axes", "Turntable axes", _turntable_section),
            ("offset", "offset", "Optical centre to the pan axis (seed 000)", _offset_section),
            ("localization", "localization", "Localized positions", _localization_section)):
        if key not in doc:
            continue
        section = top.sub(key)
        extra = (comparison,) if key == "localization" else ()
        sections.append((anchor, title, reader.guarded({key: doc[key]}, render, section, *extra)
                         if section is not None else reader.shown_as_written({key: doc[key]})))
    others = reader.others()
    if others:
        sections.append(("other", "Other keys", _other_section(others)))
    title = f"rotvis calibration report: {os.path.basename(source) or source}"
    body = [f"<h1>{_e(title)}</h1>", _header(doc, source)]
    if sections:
        body.append("<nav><ul>" + "".join(f'<li><a href="#{anchor}">{heading}</a></li>'
                                          for anchor, heading, _ in sections) + "</ul></nav>")
    else:
        body.append('<p class="note">The file holds no results yet.</p>')
    body += [f'<section id="{anchor}">\n<h2>{heading}</h2>\n{content}\n</section>'
             for anchor, heading, content in sections]
    body.append(f'<p class="note">Report written by rotvis {_e(__version__)}.</p>')
    return _PAGE.substitute(title=_e(title), style=_STYLE, body="\n".join(body))


def write_calibration_report(path: str | os.PathLike, doc: dict, source: str,
                             comparison: list[dict] | None = None) -> None:
    """Write the report of `doc` to `path`, whole or not at all."""
    write_atomically(path, calibration_report(doc, source, comparison))


# --- reading the document: what is shown, what is left for "Other keys" ------------------

class _Entries:
    """One mapping of the document, read key by key: what the report never reads stays
    visible under "Other keys" (by its dotted path)."""

    def __init__(self, reader: _Reader, mapping: dict, path: str):
        self.reader, self.mapping, self.path = reader, mapping, path
        self.read: set = set()

    def __contains__(self, key) -> bool:
        return key in self.mapping

    def get(self, key, default=None):
        self.read.add(key)
        return self.mapping.get(key, default)

    def sub(self, key) -> _Entries | None:
        """The mapping at `key`, or None when it is absent or not a mapping (it then stays
        among the other keys)."""
        value = self.mapping.get(key)
        if not isinstance(value, dict):
            return None
        self.read.add(key)
        return self.reader.entries(value, f"{self.path}.{key}" if self.path else str(key))

    def mark(self, *keys) -> None:
        """Mark `keys` as shown: the page shows them elsewhere, or summarises them (their
        σ, say), or they repeat what is shown."""
        self.read.update(keys)


class _Reader:
    """Every mapping read for the page, so that the keys left over can be listed."""

    def __init__(self):
        self.opened: list[_Entries] = []
        self.whole: list[str] = []  # paths shown as written: nothing under them is left

    def entries(self, mapping: dict, path: str) -> _Entries:
        entries = _Entries(self, mapping, path)
        self.opened.append(entries)
        return entries

    def guarded(self, parts: dict[str, object], render, *args) -> str:
        """`render(*args)`; or, when the section is not laid out as rotvis writes it, its
        `parts` (dotted path: value) as they are in the file."""
        try:
            return render(*args)
        except LAYOUT_ERRORS:
            return self.shown_as_written(parts)

    def shown_as_written(self, parts: dict[str, object]) -> str:
        self.whole.extend(parts)
        return ('<p class="note">Not laid out as this version of rotvis writes it; shown as '
                "it is in the file.</p>\n" + _generic(parts))

    def others(self) -> dict[str, object]:
        """The keys never read, by dotted path, those under a part shown whole left out."""
        out = {}
        for entries in self.opened:
            for key, value in entries.mapping.items():
                path = f"{entries.path}.{key}" if entries.path else str(key)
                if key not in entries.read and not any(
                        path == w or path.startswith((f"{w}.", f"{w}[")) for w in self.whole):
                    out[path] = value
        return out


# --- the sections ---------------------------------------------------------------------------

def _header(doc: dict, source: str) -> str:
    """Which file, when it was written (UTC), by which rotvis, and whether its images were
    simulated (the pipeline copies the image set's `simulated` mark into the file)."""
    simulated = doc.get("simulated")
    rows = [("File", _e(source)),
            ("Made", _scalar(doc["created"]) if "created" in doc else "not stamped"),
            ("Software", _scalar(doc.get("software", "not stamped"))),
            ("Schema", f"rotvis_calibration {_scalar(doc.get('rotvis_calibration'))}"),
            ("Images", f'<span class="flagged">simulated</span> (digital twin): '
                       f"{_inline(simulated)}" if "simulated" in doc
             else "not marked as simulated")]
    banner = ('<p class="simulated">These results come from simulated images (the digital '
              "twin), not from a real rig.</p>" if "simulated" in doc else "")
    return banner + _facts(rows)


def _camera_block(name: str, cam: _Entries) -> str:
    """One camera's intrinsics (px) and distortion with their σ, its RMS, views and
    coverage, and the per-view RMS chart with the rejected views in red."""
    k = cam.get("camera_matrix")
    fx_std, fy_std = cam.get("focal_std_px") or (None, None)
    cx_std, cy_std = cam.get("principal_point_std_px") or (None, None)
    per_view = cam.get("per_view_rms_px") or {}
    rejected = cam.get("rejected_views") or {}
    facts = []
    size = cam.get("image_size")
    if size is not None:
        facts.append(("Image size", f"{_num(size[0])} × {_num(size[1])} px"))
    for key, label in (("distortion_model", "Distortion model"), ("views_used", "Views used")):
        if key in cam:
            facts.append((label, _scalar(cam.get(key))))
    if rejected:
        facts.append(("Views rejected", f'<span class="flagged">{len(rejected)}</span>'))
    if "rms_px" in cam:
        facts.append(("RMS reprojection error", _px(cam.get("rms_px"))))
    if "fixed" in cam:
        facts.append(("Held fixed", ", ".join(_e(v) for v in cam.get("fixed")) or "nothing"))
    coverage = cam.sub("coverage")
    if coverage is not None:
        grid, fraction = coverage.get("grid"), coverage.get("covered_fraction")
        facts.append(("Coverage", f"{_num(100 * fraction, 0)} % of the image (a grid of "
                                  f"{_num(grid[0])} × {_num(grid[1])} cells)"))
    rows = [[label, _measured(k[i][j], std, " px")]
            for label, i, j, std in (("fx", 0, 0, fx_std), ("fy", 1, 1, fy_std),
                                     ("cx", 0, 2, cx_std), ("cy", 1, 2, cy_std))]
    if k[0][1]:
        rows.append(["skew", f"{_num(k[0][1])} px"])
    out = [_facts(facts), _table(["", "value ± 1σ"], rows, "camera matrix" + (
        "" if fx_std is not None else "; the file gives it without its uncertainty"))]
    coefficients = cam.get("dist_coeffs")
    if coefficients is not None:
        stds = cam.get("dist_coeffs_std") or []
        out.append(_table(["", "value ± 1σ"], [
            [DIST_NAMES[i] if i < len(DIST_NAMES) else f"#{i + 1}",
             _measured(v, stds[i] if i < len(stds) else None)]
            for i, v in enumerate(coefficients)], "distortion coefficients (OpenCV's order)"))
    views = sorted([(image, rms, False) for image, rms in per_view.items()]
                   + [(image, rms, True) for image, rms in rejected.items()])
    if views:
        out.append(_views_figure(views, f"Per-view RMS reprojection error of {_e(name)}",
                                 "view", "rejected as an outlier"))
    return "\n".join(out)


def _rig_section(top: _Entries, cameras: dict[str, _Entries]) -> str:
    """The auxiliary cameras' poses in the reference camera and the main camera's (the
    registration), each with its σ (deg, mm), RMS and covariance."""
    reference = top.get("rig_reference")
    rig = top.sub("rig")
    facts = []
    if reference is not None:
        facts.append(("Reference camera", _e(reference)))
    if rig is not None:
        facts += [("Rig shots", _scalar(rig.get("shots"))),
                  ("RMS of the joint refinement", _px(rig.get("rms_px")))]
    chained = rig.sub("chained") if rig is not None else None
    poses = [(name, pose) for name, cam in cameras.items()
             if (pose := cam.sub("pose_in_reference")) is not None]
    registered = top.sub("main_in_reference")
    rows, details = [], []
    for name, pose in poses + ([("main", registered)] if registered is not None else []):
        start = chained.sub(name) if chained is not None and name in chained else None
        rows.append(_pose_row(name, pose, start))
        what = ("the main camera at pan = tilt = 0" if pose is registered else f"camera {name}")
        details.append(f"<h3>Pose of {_e(what)} in {_e(reference or 'the reference')}</h3>\n"
                       + _pose_detail(pose))
    head = ["camera", "t (mm)", "rotation ± 1σ", "translation ± 1σ", "RMS", "views",
            "chain's start off by"]
    out = [_facts(facts)]
    if rows:
        out.append(_table(head, rows, "camera poses in the reference camera (x_ref = R x_cam + "
                                      "t); the main camera's from the register shots"))
    return "\n".join(out + details)


def _pose_row(name: str, pose: _Entries, start: _Entries | None) -> list[str]:
    """One camera's pose in a row: t, its σ, RMS, views, and how far the chain's start (the
    rig step's first estimate) was from the refined pose."""
    shots = pose.get("shots")
    views = _scalar(pose.get("views")) + (f" ({_scalar(shots)} shots)" if shots is not None
                                          else "")
    moved = ""
    if start is not None:
        from core.geometry.kinematics import Pose
        from core.procedures.rig import rotation_error_deg

        refined, first = Pose(pose.get("R"), pose.get("t")), Pose(start.get("R"), start.get("t"))
        moved = (f"{_num(rotation_error_deg(refined, first), 4)}°, "
                 f"{_num(float(np.linalg.norm(refined.t - first.t)), 3)} mm")
    return [_e(name), _vector(pose.get("t"), 3), f"± {_std(pose.get('rotation_std_deg'))}°",
            f"± {_std(pose.get('translation_std_mm'))} mm", _px(pose.get("rms_px")),
            views, moved]


def _pose_detail(pose: _Entries) -> str:
    """R, t and the 6 x 6 covariance of a pose, with each parameter's σ."""
    out = [_facts([("R", _matrix(pose.get("R"), 8)), ("t", f"{_vector(pose.get('t'), 4)} mm")])]
    covariance = pose.get("covariance")
    if covariance is not None:
        stds = np.sqrt(np.clip(np.diag(np.asarray(covariance, float)), 0, None))
        sigma = [f"{_std(float(np.degrees(s)))}°" for s in stds[:3]]
        sigma += [f"{_std(float(s))} mm" for s in stds[3:]]
        out.append(_table(list(POSE_PARAMETERS), [sigma], "1σ of each parameter (rotation "
                          "vector, translation)"))
        out.append(_table([""] + list(POSE_PARAMETERS), [
            [name] + [_num(v, None, 3) for v in row]
            for name, row in zip(POSE_PARAMETERS, covariance, strict=True)],
            "covariance (rotation vector in rad, translation in mm, in the reference's frame)"))
    return "\n".join(out)


def _axis_rows(label: str, entries: _Entries) -> list[list[str]]:
    """The pan and tilt lines of one fit: direction ± deg, point ± mm, off its circles."""
    rows = []
    for name in ("pan", "tilt"):
        axis = entries.sub(name)
        if axis is None:
            continue
        direction_std, point_std = axis.get("direction_std_deg"), axis.get("point_std_mm")
        rows.append([label, name, _vector(axis.get("direction"), 6),
                     f"± {_std(direction_std)}°" if direction_std is not None else "",
                     f"{_vector(axis.get('point'), 3)} mm",
                     f"± {_std(point_std)} mm" if point_std is not None else "",
                     f"{_num(axis.get('rms_mm'), 4)} mm" if "rms_mm" in axis else ""])
    return rows


def _turntable_section(table: _Entries) -> str:
    """The axes (the result, in aux1, seed 001's), their diagnostics, the angle-error
    curves and the per-frame RMS with the frames left out in red."""
    frame = table.get("frame")
    facts = [("Axes written in", _e(frame))]
    if "method" in table:
        facts.append(("Method", "joint fit" if table.get("method") == "joint"
                      else _e(table.get("method"))))
    if "frames_used" in table:
        facts.append(("Frames used", _scalar(table.get("frames_used"))))
    if "rms_px" in table:
        facts.append(("RMS reprojection error", _px(table.get("rms_px"))))
    rows = _axis_rows(f"result, in {_e(frame)}", table)
    reference = table.sub("in_reference")
    if reference is not None:
        rows += _axis_rows(f"the same, in {_e(reference.get('frame'))}", reference)
    paper = table.sub("seed_001")
    if paper is not None:
        rows += _axis_rows(f"seed 001's pipeline, in {_e(paper.get('frame'))}", paper)
    out = [_facts(facts),
           _table(["", "axis", "direction", "± 1σ", "point", "± 1σ", "off its circles (RMS)"],
                  rows, "axis lines: unit direction and the foot of the perpendicular from "
                        "the frame's origin; tilt at pan = 0")]
    out.append(_facts(_turntable_diagnostics(table, reference, paper)))
    errors = table.get("angle_errors")
    if errors:
        out.append(_angle_errors(table, errors))
    frame_rms = table.get("frame_rms_px") or {}
    left_out = table.get("frames_left_out") or {}
    views = sorted([(image, rms, False) for image, rms in frame_rms.items()]
                   + [(image, rms, True) for image, rms in left_out.items()])
    if views:
        out.append(_views_figure(views, "Per-frame RMS reprojection error of the axes fit",
                                 "frame", "left out: disagrees with the other frames"))
    return "\n".join(out)


def _turntable_diagnostics(table: _Entries, reference: _Entries | None,
                           paper: _Entries | None) -> list[tuple[str, str]]:
    """Skew, miss distance, reading noise, the range calibrated, frames left out, and how
    far seed 001's pipeline is from the joint fit."""
    rows = []
    for key, label, unit, decimals in (
            ("skew_deg", "Tilt from perpendicular to pan", "°", 4),
            ("miss_distance_mm", "Tilt misses pan by", " mm", 3),
            ("reading_noise_deg", "The readings' noise (1σ)", "°", 4)):
        if key in table:
            rows.append((label, f"{_num(table.get(key), decimals)}{unit}"))
    ranges = table.sub("calibrated_range_deg")
    if ranges is not None:
        for name in ("pan", "tilt"):
            span = ranges.get(name)
            rows.append((f"{name.capitalize()} readings calibrated",
                         f"{_num(span[0])} to {_num(span[1])}°" if span else "all round"))
    if "frames_left_out" in table:
        count = len(table.get("frames_left_out") or {})
        rows.append(("Frames left out", f'<span class="flagged">{count}</span>' if count
                     else "none"))
    comparable = reference if reference is not None else table
    if paper is not None and comparable.get("frame") == paper.get("frame"):
        from core.geometry.kinematics import Axis
        from core.procedures.axes import direction_error_deg, position_error_mm

        for name in ("pan", "tilt"):
            lines = [e.mapping.get(name) for e in (comparable, paper)]
            if all(isinstance(line, dict) and "direction" in line and "point" in line
                   for line in lines):
                ours, theirs = (Axis(line["direction"], line["point"]) for line in lines)
                rows.append((f"Seed 001's {name} axis from the joint fit's",
                             f"{_num(direction_error_deg(theirs, ours), 4)}°, "
                             f"{_num(position_error_mm(theirs, ours), 3)} mm"))
    return rows


def _angle_errors(table: _Entries, errors: list) -> str:
    """The turntable's angle error (measured from the images minus the reading) per shot:
    a chart per sweep (pan at tilt 0, tilt at pan 0) with σ error bars, the RMS and the
    largest, and the table."""
    entries = [table.reader.entries(e, f"{table.path}.angle_errors[{i}]")
               if isinstance(e, dict) else e for i, e in enumerate(errors)]
    records = [e for e in entries if isinstance(e, _Entries)]
    out = []
    for axis, other in (("pan", "tilt"), ("tilt", "pan")):
        points = [(e.mapping[f"{axis}_deg"], e.mapping[f"{axis}_error_deg"],
                   e.mapping.get(f"{axis}_error_std_deg")) for e in records
                  if e.mapping.get(f"{other}_deg") == 0 and _is_number(e.mapping.get(
                      f"{axis}_error_deg")) and _is_number(e.mapping.get(f"{axis}_deg"))]
        if len(points) < 2:
            continue
        values = np.array([p[1] for p in points])
        worst = points[int(np.argmax(np.abs(values)))]
        out.append(f"<figure>{_error_bar_chart(points, f'{axis} reading (°)', 'error (°)')}"
                   f"<figcaption>The {axis} angle error over the {axis} sweep (at {other} 0), "
                   f"measured from the images minus the reading, ± 1σ: RMS "
                   f"{_num(float(np.sqrt(np.mean(values ** 2))), 4)}°, largest "
                   f"{_num(worst[1], 4)}° at {axis} {_num(worst[0])}°.</figcaption></figure>")
    rows = []
    for e in entries:
        if not isinstance(e, _Entries):
            rows.append([_generic(e), "", "", "", ""])
            continue
        rows.append([_scalar(e.get("shot")), f"{_num(e.get('pan_deg'))}°",
                     f"{_num(e.get('tilt_deg'))}°",
                     _measured(e.get("pan_error_deg"), e.get("pan_error_std_deg"), "°"),
                     _measured(e.get("tilt_error_deg"), e.get("tilt_error_std_deg"), "°")])
    out.append(_table(["shot", "pan reading", "tilt reading", "pan error ± 1σ",
                       "tilt error ± 1σ"], rows, "the turntable's angle error per shot"))
    return "\n".join(out)


def _offset_section(offset: _Entries) -> str:
    """Seed 000's distance ± σ (mm), azimuth ± σ (deg) and move, the three methods side by
    side, the fit's residuals and reading errors, and the check after the move."""
    method = offset.get("method")
    sweep = offset.get("sweep_deg")
    facts = []
    if method is not None:
        facts.append(("Method", _e(method) + (" fit" if method == "joint" else "")))
    if "frames_used" in offset:
        facts.append(("Frames", _scalar(offset.get("frames_used"))
                      + (f", {_num(sweep[0])} to {_num(sweep[1])}°" if sweep else "")))
    facts.append(("Distance of the optical centre from the pan axis", '<span class="result">'
                  + _measured(offset.get("distance_mm"), offset.get("distance_std_mm"), " mm")
                  + "</span>"))
    facts.append(("Azimuth (seed 000's ω)", _measured(offset.get("azimuth_deg"),
                                                      offset.get("azimuth_std_deg"), "°")))
    move = offset.get("move_camera_mm")
    if move is not None:
        facts.append(("Move of the optical centre onto the axis (the camera's own axes)",
                      f"x {_num(move[0], 3)}, y {_num(move[1], 3)}, z {_num(move[2], 3)} mm"))
    world = offset.sub("move_world_mm")
    if world is not None:
        facts.append(("Seed 000's eq. 13", f"dY {_num(world.get('dY'), 3)} mm, "
                                           f"dZ {_num(world.get('dZ'), 3)} mm"))
    if "rms_px" in offset:
        facts.append(("RMS reprojection error", _px(offset.get("rms_px"))))
    if "reading_noise_deg" in offset:
        facts.append(("The readings' noise (1σ)", f"{_num(offset.get('reading_noise_deg'), 4)}°"))
    axis = offset.sub("axis_in_camera")
    if axis is not None:
        facts.append(("Pan axis in the camera's frame", f"direction "
                      f"{_vector(axis.get('direction'), 6)}, point "
                      f"{_vector(axis.get('point'), 3)} mm"))
    out = [_facts(facts)]
    methods = offset.sub("methods")
    if methods is not None:
        out.append(_offset_methods(methods, offset.get("per_pair_mm")))
    residuals = offset.sub("residuals")
    if residuals is not None:
        residuals.mark("rms_px")  # the section's own, above
        per_frame = residuals.get("per_frame_rms_px") or {}
        if per_frame:
            out.append(_views_figure(sorted((i, r, False) for i, r in per_frame.items()),
                                     "Per-frame RMS reprojection error of the offset fit",
                                     "frame"))
    reading_errors = offset.get("reading_errors_deg")
    if reading_errors:
        out.append(_table(["frame", "reading error"], [
            [_e(image), f"{_num(value, 4)}°"] for image, value in reading_errors.items()],
            "each frame's reading error, as the joint fit estimates it"))
    check = offset.sub("verification")
    if check is not None:
        out.append("<h3>The check after the move</h3>\n" + _offset_check(check))
    return "\n".join(out)


def _offset_methods(methods: _Entries, closed_pairs) -> str:
    """The three methods side by side: the joint fit (the result), the coordinate
    transformation (seed 000's ref. 20) and the closed form (seed 000)."""
    rows = []
    joint = methods.sub("joint")
    if joint is not None:
        rows.append(["joint fit", _measured(joint.mapping.get("distance_mm"),
                                            joint.mapping.get("distance_std_mm"), " mm"),
                     "the result, above"])
        joint.mark(*joint.mapping)  # the result, shown above
    transform = methods.sub("coordinate_transformation")
    if transform is not None:
        # its move and axis: the result's (above) are the ones to use
        transform.mark("move_camera_mm", "move_world_mm", "axis_in_camera")
        pairs = transform.get("per_pair_mm") or {}
        note = f"azimuth {_num(transform.get('azimuth_deg'), 2)}°"
        if pairs:
            values = list(pairs.values())
            note += (f"; the first frame paired with each other one: {_num(min(values), 2)} to "
                     f"{_num(max(values), 2)} mm over {len(values)} pairs")
        rows.append(["coordinate transformation", f"{_num(transform.get('distance_mm'), 3)} mm",
                     note])
    closed = methods.sub("closed_form")
    if closed is not None:
        frames = closed.get("frames") or []
        holds = closed.get("assumption_holds")
        note = (f"{_scalar(closed.get('pairs'))} pairs of corners, median "
                f"{_num(closed.get('median_mm'), 3)} mm, frames "
                f"{' and '.join(_e(f) for f in frames)} ({_num(closed.get('theta_deg'))}° "
                f"apart); its model misses the second view by "
                f"{_num(closed.get('model_residual_px'), 3)} px")
        if holds is False:
            note += ('; <span class="flagged">its assumption (the offset along the optical '
                     "axis, the axis parallel to the camera's y axis) does not hold: "
                     "biased</span>")
        if closed_pairs:
            note += f"; the first pairs: {_vector(closed_pairs, 2)} mm"
        rows.append(["closed form", _measured(closed.get("mean_mm"), closed.get("std_mm"),
                                              " mm"), note])
    return _table(["method", "distance ± 1σ", ""], rows, "the methods on the same frames")


def _offset_check(check: _Entries) -> str:
    """The sweep after the move: the optical centres' spread (mm) and the distance left."""
    std = check.get("std_mm")
    facts = [("Frames", _scalar(check.get("frames")))]
    if std is not None:
        facts.append(("Optical centres' spread (1σ, PnP)",
                      f"x {_num(std[0], 3)}, y {_num(std[1], 3)}, z {_num(std[2], 3)} mm"))
    for key, label in (("max_from_centroid_mm", "Farthest from their centroid"),):
        if key in check:
            facts.append((label, f"{_num(check.get(key), 3)} mm"))
    if "centroid_mm" in check:
        facts.append(("Their centroid, in the board's frame",
                      f"{_vector(check.get('centroid_mm'), 3)} mm"))
    if "distance_mm" in check:
        facts.append(("Distance to the axis after the move", '<span class="result">'
                      + _measured(check.get("distance_mm"), check.get("distance_std_mm"),
                                  " mm") + "</span>"))
    if "move_camera_mm" in check:
        facts.append(("The move still to make (the camera's axes)",
                      f"{_vector(check.get('move_camera_mm'), 3)} mm"))
    return _facts(facts)


def _localization_section(located: _Entries, comparison: list[dict] | None) -> str:
    """Every position's xyz ± σ per coordinate (mm), and the reference distances' table."""
    facts = [("Frame", _e(located.get("frame")))]
    if "turntable" in located:
        facts.append(("Turntable", _e(located.get("turntable"))))
    positions = located.sub("positions")
    rows = []
    for name in (positions.mapping if positions is not None else {}):
        p = positions.sub(name)
        if p is None:
            continue
        xyz, stds = p.get("xyz"), p.get("xyz_std_mm") or (None, None, None)
        p.mark("covariance_mm2")  # summarised by the σ columns
        bias = ""
        if "circle_bias_px" in p:
            bias = (f"{_num(p.get('circle_bias_px'), significant=2)} px "
                    f"({_num(p.get('circle_bias_shift_mm'), significant=2)} mm)")
        rows.append([_e(name)] + [_measured(v, s, "") for v, s in zip(xyz, stds, strict=True)]
                    + [f"{_num(p.get('std_mm'), 3)}", _scalar(p.get("frames")),
                       _num(p.get("rms_px"), significant=3), bias,
                       ", ".join(_e(i) for i in p.get("images") or [])])
    out = [_facts(facts), _table(
        ["position", "x ± 1σ (mm)", "y ± 1σ (mm)", "z ± 1σ (mm)", "σ (mm, √trace)", "frames",
         "RMS (px)", "circle-centre bias corrected", "images"], rows,
        "the centroid of the target's points; the full covariances are in the file "
        "(covariance_mm2)")]
    if comparison:
        out.append("<h3>Against the reference distances</h3>")
        out.append(_table(["from", "to", "reference (mm)", "measured (mm)", "error (mm)",
                           "± 1σ (mm)"], [
            [_e(r["from"]), _e(r["to"]), _num(r["reference_mm"], 3), _num(r["measured_mm"], 3),
             _num(r["error_mm"], 3, sign=True), _num(r["std_mm"], 3)] for r in comparison],
            "seed 001's Table 2: measured against reference distances"))
        mean = float(np.mean([abs(r["error_mm"]) for r in comparison]))
        out.append(f"<p>Mean absolute error {_num(mean, 3)} mm over {len(comparison)} "
                   "distances.</p>")
    return "\n".join(out)


def _other_section(others: dict[str, object]) -> str:
    """The keys no section reads, by dotted path, as they are in the file."""
    return ('<p class="note">Keys this version of the report does not lay out, as they are '
            "in the file.</p>\n" + _table(["key", "value"], [[_e(k), _generic(v)]
                                                             for k, v in others.items()]))


# --- charts ---------------------------------------------------------------------------------

def _views_figure(views: list[tuple[str, object, bool]], caption: str, unit: str = "view",
                  flagged: str = "") -> str:
    """A bar chart of the RMS (px) of each view (or frame), the flagged ones in red, and
    the numbered list of them under it. `views`: (image, rms_px, flagged)."""
    bars = [(number, image, rms, bad) for number, (image, rms, bad) in enumerate(views, 1)
            if _is_number(rms) and math.isfinite(rms)]
    count = sum(bad for *_, bad in views)
    legend = (f'; <span class="flagged">red: {flagged} ({count})</span>' if count else "")
    items = "".join(
        ('<li class="flagged">' if bad else "<li>") + f"{_e(image)}: {_px(rms)}"
        + (f" ({flagged})" if bad else "") + "</li>" for image, rms, bad in views)
    chart = _bar_chart(bars, "RMS (px)", unit) if bars else ""
    return (f"<figure>{chart}<figcaption>{caption}, one bar a {unit}, numbered as below"
            f"{legend}.</figcaption></figure>\n<ol class=\"views\">{items}</ol>")


def _bar_chart(bars: list[tuple[int, str, float, bool]], y_label: str, x_label: str) -> str:
    """Bars (number, label, value, flagged) from zero, the flagged ones red."""
    width, height = CHART_SIZE
    left, right, top, bottom = CHART_MARGINS
    plot_w, plot_h = width - left - right, height - top - bottom
    highest = max(max(v for *_, v, _ in bars), 0.0) or 1.0
    ticks, decimals = _ticks(0.0, highest * 1.05)
    y_max = max(ticks[-1], highest * 1.05)
    step = plot_w / len(bars)
    parts = _y_axis(ticks, decimals, lambda v: top + plot_h * (1 - v / y_max), y_label)
    for i, (number, label, value, flagged) in enumerate(bars):
        bar_h = plot_h * max(value, 0.0) / y_max
        parts.append(f'<rect x="{left + i * step + 0.1 * step:.2f}" y="{top + plot_h - bar_h:.2f}"'
                     f' width="{0.8 * step:.2f}" height="{bar_h:.2f}" fill="'
                     f'{FLAGGED_COLOUR if flagged else BAR_COLOUR}"><title>{number}: '
                     f"{_e(label)}: {_px(value)}</title></rect>")
    every = math.ceil(len(bars) / 20)
    parts += [f'<text x="{left + (i + 0.5) * step:.2f}" y="{top + plot_h + 14}" '
              f'text-anchor="middle">{bars[i][0]}</text>' for i in range(0, len(bars), every)]
    parts.append(f'<line x1="{left}" y1="{top + plot_h}" x2="{left + plot_w}" '
                 f'y2="{top + plot_h}" stroke="#333"/>')
    parts.append(f'<text x="{left + plot_w / 2}" y="{height - 4}" text-anchor="middle">'
                 f"{x_label}</text>")
    return _svg(parts)


def _error_bar_chart(points: list[tuple[float, float, object]], x_label: str,
                     y_label: str) -> str:
    """A curve of (x, y, σ of y) with ± 1σ error bars and the zero line."""
    width, height = CHART_SIZE
    left, right, top, bottom = CHART_MARGINS
    plot_w, plot_h = width - left - right, height - top - bottom
    points = sorted((x, y, s if _is_number(s) and math.isfinite(s) else 0.0)
                    for x, y, s in points)
    xs = [p[0] for p in points]
    x_low, x_high = min(xs), max(xs)
    if x_high == x_low:
        x_low, x_high = x_low - 1, x_high + 1
    y_low = min(0.0, min(y - s for _, y, s in points))
    y_high = max(0.0, max(y + s for _, y, s in points))
    pad = 0.08 * (y_high - y_low) or 1.0
    y_low, y_high = y_low - pad, y_high + pad

    def px(x: float) -> float:
        return left + plot_w * (x - x_low) / (x_high - x_low)

    def py(y: float) -> float:
        return top + plot_h * (y_high - y) / (y_high - y_low)

    y_ticks, y_decimals = _ticks(y_low, y_high)
    x_ticks, x_decimals = _ticks(x_low, x_high, 8)
    parts = _y_axis(y_ticks, y_decimals, py, y_label)
    parts += [f'<text x="{px(t):.2f}" y="{top + plot_h + 14}" text-anchor="middle">'
              f"{t:.{x_decimals}f}</text>" for t in x_ticks]
    parts.append(f'<line x1="{left}" y1="{py(0):.2f}" x2="{left + plot_w}" y2="{py(0):.2f}" '
                 'stroke="#888" stroke-dasharray="4 3"/>')
    parts.append(f'<text x="{left + plot_w / 2}" y="{height - 4}" text-anchor="middle">'
                 f"{_e(x_label)}</text>")
    parts.append('<polyline fill="none" stroke="#4a6fa5" stroke-width="1" points="'
                 + " ".join(f"{px(x):.2f},{py(y):.2f}" for x, y, _ in points) + '"/>')
    for x, y, s in points:
        parts.append(f'<g stroke="#333"><line x1="{px(x):.2f}" y1="{py(y - s):.2f}" '
                     f'x2="{px(x):.2f}" y2="{py(y + s):.2f}"/><line x1="{px(x) - 2:.2f}" '
                     f'y1="{py(y - s):.2f}" x2="{px(x) + 2:.2f}" y2="{py(y - s):.2f}"/>'
                     f'<line x1="{px(x) - 2:.2f}" y1="{py(y + s):.2f}" x2="{px(x) + 2:.2f}" '
                     f'y2="{py(y + s):.2f}"/></g><circle cx="{px(x):.2f}" cy="{py(y):.2f}" '
                     f'r="2.2" fill="#4a6fa5"><title>{_num(x)}: {_measured(y, s, "°")}'
                     "</title></circle>")
    return _svg(parts)


def _y_axis(ticks: list[float], decimals: int, py, label: str) -> list[str]:
    """Grid lines and labels of the value axis, and its name."""
    left, right, top, bottom = CHART_MARGINS
    width, height = CHART_SIZE
    parts = [f'<line x1="{left}" y1="{py(t):.2f}" x2="{width - right}" y2="{py(t):.2f}" '
             f'stroke="#e2e2e2"/><text x="{left - 5}" y="{py(t) + 4:.2f}" '
             f'text-anchor="end">{t:.{decimals}f}</text>' for t in ticks]
    middle = top + (height - top - bottom) / 2
    parts.append(f'<text transform="translate(12 {middle:.1f}) rotate(-90)" '
                 f'text-anchor="middle">{_e(label)}</text>')
    return parts


def _svg(parts: list[str]) -> str:
    """The chart's elements in an inline SVG that scales to the page's width."""
    width, height = CHART_SIZE
    return (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}" '
            f'width="{width}" height="{height}" font-size="11" role="img">'
            + "".join(parts) + "</svg>")


def _ticks(low: float, high: float, count: int = 5) -> tuple[list[float], int]:
    """Round values from `low` to `high`, about `count` of them (steps of 1, 2 or 5 times a
    power of ten), and the decimals to print them with."""
    raw = (high - low) / count
    magnitude = 10.0 ** math.floor(math.log10(raw))
    step = next(m * magnitude for m in (1, 2, 5, 10) if m * magnitude >= raw * (1 - 1e-9))
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    first, last = math.ceil(low / step - 1e-9), math.floor(high / step + 1e-9)
    return [k * step for k in range(first, last + 1)], decimals


# --- text -----------------------------------------------------------------------------------

def _e(value) -> str:
    """Any value from the file as HTML text."""
    return html.escape(str(value), quote=True)


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _num(value, decimals: int | None = None, significant: int = 6, sign: bool = False) -> str:
    """A number with `decimals` places (or `significant` digits); anything else as written."""
    if not _is_number(value):
        return _scalar(value)
    if not math.isfinite(value):
        return "undetermined" if math.isnan(value) else ("∞" if value > 0 else "−∞")
    plus = "+" if sign else ""
    return (f"{value:{plus}.{decimals}f}" if decimals is not None
            else f"{value:{plus}.{significant}g}")


def _std_decimals(std) -> int | None:
    """The decimals that give a one-sigma uncertainty two significant digits."""
    if not _is_number(std) or not math.isfinite(std) or std <= 0:
        return None
    return max(0, 1 - math.floor(math.log10(std)))


def _std(std) -> str:
    """A one-sigma uncertainty alone, to two significant digits."""
    decimals = _std_decimals(std)
    return _num(std) if decimals is None else f"{std:.{decimals}f}"


def _measured(value, std, unit: str = "") -> str:
    """'value ± σ unit', the value rounded where its σ's second significant digit is."""
    decimals = _std_decimals(std)
    if std is None:
        return f"{_num(value)}{unit}"
    if decimals is None or not _is_number(value) or not math.isfinite(value):
        return f"{_num(value)} ± {_num(std)}{unit}"
    return f"{value:.{decimals}f} ± {std:.{decimals}f}{unit}"


def _px(value) -> str:
    """An RMS in pixels, to three significant digits."""
    return f"{_num(value, significant=3)} px"


def _scalar(value) -> str:
    """A number, text or nothing from the file, as HTML text."""
    if value is None:
        return "—"
    if _is_number(value):
        return _num(value)
    return _e(value)


def _vector(values, decimals: int) -> str:
    """A list of numbers as [a, b, c] with `decimals` places; anything else as written."""
    if isinstance(values, list | tuple) and all(_is_number(v) for v in values):
        return "[" + ", ".join(_num(v, decimals) for v in values) + "]"
    return _generic(values)


def _matrix(rows, decimals: int) -> str:
    """A matrix of numbers as a bracketed table; anything else as written."""
    if not (isinstance(rows, list | tuple) and rows and all(
            isinstance(r, list | tuple) and all(_is_number(v) for v in r) for r in rows)):
        return _generic(rows)
    return ('<table class="matrix">' + "".join(
        "<tr>" + "".join(f"<td>{_num(v, decimals)}</td>" for v in row) + "</tr>"
        for row in rows) + "</table>")


def _inline(value) -> str:
    """A small mapping of scalars on one line ("scenario full, seed 1"), else as written."""
    if isinstance(value, dict) and all(not isinstance(v, dict | list) for v in value.values()):
        return ", ".join(f"{_e(k)} {_scalar(v)}" for k, v in value.items()) or "yes"
    return _generic(value)


def _generic(value) -> str:
    """Any value of the file as HTML: mappings as key-value tables, lists of scalars on one
    line, other lists numbered."""
    if isinstance(value, dict):
        if not value:
            return "(empty)"
        return _facts([(_e(k), _generic(v)) for k, v in value.items()])
    if isinstance(value, list | tuple):
        if all(not isinstance(v, dict | list | tuple) for v in value):
            return "[" + ", ".join(_scalar(v) for v in value) + "]"
        return "<ol>" + "".join(f"<li>{_generic(v)}</li>" for v in value) + "</ol>"
    return _scalar(value)


def _facts(rows: list[tuple[str, str]]) -> str:
    """A two-column table of labels and values, both HTML already."""
    if not rows:
        return ""
    return ("<table>" + "".join(f"<tr><th>{label}</th><td>{value}</td></tr>"
                                for label, value in rows) + "</table>")


def _table(head: list[str], rows: list[list[str]], caption: str = "") -> str:
    """A table of HTML cells under a header row (the caller escapes the file's strings)."""
    if not rows:
        return ""
    caption_html = f"<caption>{caption}</caption>" if caption else ""
    return (f"<table>{caption_html}<tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"
            + "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
            + "</table>")
