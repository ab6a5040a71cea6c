"""`rotvis report`: the HTML page of a calibration file made by the real pipeline on the
digital twin, read back with the standard library's parser: the file's numbers with their
σ, the charts, escaping, bad files, a file without results."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import numpy as np
import pytest
import yaml

from app.cli.main import main
from core.calibration.document import calibration_from_document, load_calibration
from core.reporting.report import calibration_report

HOSTILE = "<script>alert('x')</script>"
pytestmark = pytest.mark.xdist_group("report")  # one worker makes `calibrated`, once


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory, rendered, twin_detections):
    """calibration.yaml from `rotvis batch` on three twin sets: the main camera's
    intrinsics, then the offset (seed 000), then the localization (seed 001) through the
    twin's true axes, given with σ (an axes set takes some 45 s to render: too long here).
    Detections come from the run's shared cache (`shared_detections`: this fixture
    outlives the per-test private one), as the other tests of these sets take theirs."""
    root = tmp_path_factory.mktemp("report")
    calibration = root / "calibration.yaml"
    intrinsics = rendered("intrinsics", 2)
    offset = rendered("offset", 3, sweep_deg=(-9.0, 9.0, 1.5))
    localize = rendered("localize", 3)
    table = yaml.safe_load((localize / "truth.yaml").read_text())["turntable"]
    for name in ("pan", "tilt"):
        table[name] = {**table[name], "direction_std_deg": 0.002, "point_std_mm": 0.01}
    table["calibrated_range_deg"] = {"tilt": [-40.0, 40.0]}
    axes = root / "axes.yaml"
    axes.write_text(yaml.safe_dump({"rotvis_calibration": 1, "turntable": table}))
    with pytest.MonkeyPatch.context() as environment:
        environment.setenv("ROTVIS_CACHE_DIR", str(twin_detections))
        for folder, extra in ((intrinsics, []), (offset, []),
                              (localize, ["--calib", str(axes)])):
            assert main(["batch", str(folder), "-o", str(calibration), "-q", *extra]) == 0
    return calibration


class Page(HTMLParser):
    """A page as the standard library's parser reads it: whether its elements nest and
    close, its text, its table rows (cell texts), the attributes of every element."""

    VOID = {"meta", "br", "hr", "img", "input", "link", "wbr"}

    def __init__(self, text: str):
        super().__init__()
        self.open: list[str] = []
        self.problems: list[str] = []
        self.elements: list[tuple[str, dict]] = []
        self.rows: list[list[str]] = []  # every row, nested tables' too
        self.chunks: list[str] = []
        self.open_rows: list[list[str]] = []
        self.open_cells: list[list[str]] = []
        self.titles: list[str] = []  # <title> texts: the page's, then each chart mark's
        self.feed(text)
        self.close()
        if self.open:
            self.problems.append(f"left open: {self.open}")
        self.text = "".join(self.chunks)

    def handle_starttag(self, tag, attrs):
        self.elements.append((tag, dict(attrs)))
        if tag == "tr":
            self.rows.append([])
            self.open_rows.append(self.rows[-1])
        elif tag in ("td", "th"):
            self.open_cells.append([])
        elif tag == "title":
            self.titles.append("")
        if tag not in self.VOID:
            self.open.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.elements.append((tag, dict(attrs)))

    def handle_endtag(self, tag):
        if not self.open or self.open[-1] != tag:
            self.problems.append(f"</{tag}> closes {self.open[-1:] or 'nothing'}")
            return
        self.open.pop()
        if tag == "tr":
            self.open_rows.pop()
        elif tag in ("td", "th"):
            self.open_rows[-1].append("".join(self.open_cells.pop()).strip())

    def handle_data(self, data):
        self.chunks.append(data)
        for cell in self.open_cells:  # a cell's text includes its nested tables'
            cell.append(data)
        if self.open and self.open[-1] == "title":
            self.titles[-1] += data

    def row(self, first: str) -> list[str]:
        matches = [r for r in self.rows if r and r[0] == first]
        assert len(matches) == 1, f"{len(matches)} rows start with {first!r}"
        return matches[0]

    def tags(self, name: str) -> list[dict]:
        return [attrs for tag, attrs in self.elements if tag == name]


def _read(path) -> Page:
    page = Page(path.read_text(encoding="utf-8"))
    assert page.problems == []
    return page


def _assert_shows(cell: str, value: float, std: float, unit: str = "") -> None:
    """`cell` is 'value ± σ unit', σ to two significant digits and the value rounded at
    the same place: both within half a unit of that place of the file's numbers."""
    match = re.fullmatch(r"(-?\d+(?:\.(\d+))?) ± (\d+(?:\.\d+)?)" + re.escape(unit), cell)
    assert match, f"{cell!r} is not 'value ± σ{unit}'"
    half = 0.5 * 10.0 ** -len(match.group(2) or "")
    assert abs(float(match.group(1)) - value) <= half * 1.000001
    assert abs(float(match.group(3)) - std) <= half * 1.000001
    assert len(match.group(3).replace(".", "").lstrip("0")) == 2


def _run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_the_report_shows_the_files_numbers(calibrated, tmp_path, capsys):
    doc = yaml.safe_load(calibrated.read_text())
    out = tmp_path / "notebook.html"
    code, stdout, _ = _run(["report", str(calibrated), "-o", str(out)], capsys)
    assert code == 0 and stdout.strip() == f"wrote {out}"
    page = _read(out)
    assert page.titles[0] == "rotvis calibration report: calibration.yaml"
    assert str(calibrated) in page.text and doc["created"] in page.text
    assert "Results here come from simulated images" in page.text
    assert page.row("Images")[1].startswith("simulated (the digital twin) for the intrinsics "
                                            "of camera main")
    # every section's state and provenance: made by which command from which images
    states = [r[1] for r in page.rows if r[0] == "State"]
    assert states and set(states) == {"valid"}
    made = [r[1] for r in page.rows if r[0] == "Made by"]
    assert made[0].startswith("rotvis batch, rotvis ") and len(made) == len(states)
    assert any(r[0] == "Image set" and "intrinsics-2/imageset.yaml" in r[1] for r in page.rows)
    assert [r[1] for r in page.rows if r[0] == "Computed from"] == [
        "the intrinsics of camera main",  # the offset's
        "the turntable's axes; the intrinsics of camera main"]  # the positions'
    # self-contained: no script, nothing loaded from elsewhere, links only within the page
    assert not page.tags("script") and not page.tags("link") and not page.tags("img")
    assert all(a["href"].startswith("#") for a in page.tags("a"))
    assert "Not laid out" not in page.text
    # every camera's focal lengths and principal point with their σ, as in the file
    fx_rows = [r for r in page.rows if r[0] == "fx"]
    assert len(fx_rows) == len(doc["cameras"]) == 1
    camera = doc["cameras"]["main"]
    k = camera["camera_matrix"]
    _assert_shows(fx_rows[0][1], k[0][0], camera["focal_std_px"][0], " px")
    _assert_shows(page.row("fy")[1], k[1][1], camera["focal_std_px"][1], " px")
    _assert_shows(page.row("cx")[1], k[0][2], camera["principal_point_std_px"][0], " px")
    _assert_shows(page.row("k1")[1], camera["dist_coeffs"][0], camera["dist_coeffs_std"][0])
    views = camera["per_view_rms_px"]
    rects = page.tags("rect")
    assert len(rects) >= len(views) and {r["fill"] for r in rects[:len(views)]} == {"#4a6fa5"}
    # the offset and its check
    offset = doc["offset"]
    _assert_shows(page.row("distance of the optical centre from the pan axis")[1],
                  offset["distance_mm"], offset["distance_std_mm"], " mm")
    _assert_shows(page.row("azimuth of the optical centre about the pan axis")[1],
                  offset["azimuth_deg"], offset["azimuth_std_deg"], "°")
    check = offset["verification"]
    _assert_shows(page.row("distance to the axis after the move")[1], check["distance_mm"],
                  check["distance_std_mm"], " mm")
    assert f"{offset['methods']['closed_form']['pairs']} pairs of corners" in page.text
    assert "does not hold" in page.row("closed form")[2]
    # the axes (given) and every localized position with its σ per coordinate
    [pan] = [r for r in page.rows if r[:2] == ["result, in main", "pan"]]
    assert pan[3] == "± 0.0020°" and pan[5] == "± 0.010 mm"
    assert "tilt readings calibrated: -40 to 40°" in page.text
    positions = doc["localization"]["positions"]
    assert len(positions) == 12
    for name, p in positions.items():
        row = page.row(name)
        for cell, value, std in zip(row[1:4], p["xyz"], p["xyz_std_mm"], strict=True):
            _assert_shows(cell, value, std)
        assert float(row[4]) == pytest.approx(p["radial_std_mm"], abs=5e-4)
    # what the report does not lay out is listed, not dropped
    assert page.row("turntable.reading_offset_deg")[1] == "[0, 0]"


def test_default_output_and_reference_distances(calibrated, tmp_path, capsys):
    positions = load_calibration(calibrated).localization.positions
    reference = tmp_path / "distances.csv"
    measured = float(np.linalg.norm(positions["P04"].xyz_mm - positions["P01"].xyz_mm))
    written = f"{measured + 0.25:.4f}"
    reference.write_text(f"from,to,distance_mm\nP01,P04,{written}\n")
    default = calibrated.with_name("report.html")
    code, _, _ = _run(["report", str(calibrated), "--reference", str(reference)], capsys)
    assert code == 0 and default.exists()
    [row] = [r for r in _read(default).rows if r[:2] == ["P01", "P04"]]
    assert row[2] == f"{float(written):.3f}"  # the reference as written, to 3 decimals
    assert float(row[4]) == pytest.approx(-0.25, abs=1e-3)
    reference.write_text("from,to,distance_mm\nP01,P99,100\n")
    code, _, err = _run(["report", str(calibrated), "-o", str(tmp_path / "r.html"),
                         "--reference", str(reference)], capsys)
    assert code == 2 and "P99" in err and not (tmp_path / "r.html").exists()


def test_rejected_views_are_red_and_the_angle_error_curve_has_its_error_bars(calibrated):
    doc = yaml.safe_load(calibrated.read_text())
    camera = doc["cameras"]["main"]
    worst = max(camera["per_view_rms_px"], key=camera["per_view_rms_px"].get)
    camera["rejected_views"] = {worst: camera["per_view_rms_px"].pop(worst)}
    sweep = [(-20.0, 0.004, 0.001), (-10.0, -0.002, 0.002), (0.0, 0.001, 0.001),
             (10.0, -0.006, 0.003)]
    doc["turntable"]["angle_errors"] = [
        {"shot": k, "pan_deg": pan, "tilt_deg": 0.0, "pan_error_deg": error,
         "tilt_error_deg": 0.0, "pan_error_std_deg": std, "tilt_error_std_deg": 0.001}
        for k, (pan, error, std) in enumerate(sweep)]
    page = Page(calibration_report(calibration_from_document(doc, "test", None),
                                   "calibration.yaml"))
    assert page.problems == []
    red = [r for r in page.tags("rect") if r["fill"] == "#c0392b"]
    assert len(red) == 1
    flagged = [t for t in page.titles if worst in t]
    assert flagged and flagged[0].endswith(f"{camera['rejected_views'][worst]:.3g} px")
    assert f"{worst}: " in page.text and "(rejected as an outlier)" in page.text
    # the pan curve: a point a shot, each with its error as value ± σ, and its error bar
    points = [t for t in page.titles if re.fullmatch(r"-?\d+: .* ± .*°", t)]
    assert points == ["-20: 0.0040 ± 0.0010°", "-10: -0.0020 ± 0.0020°",
                      "0: 0.0010 ± 0.0010°", "10: -0.0060 ± 0.0030°"]
    bars = [line for line in page.tags("line")
            if line["x1"] == line["x2"] and line["y1"] != line["y2"]]
    lengths = sorted(abs(float(b["y1"]) - float(b["y2"])) for b in bars)
    assert len(lengths) == 4 and lengths[-1] == pytest.approx(3 * lengths[0], rel=1e-2)
    assert "RMS 0.0038°, largest -0.0060° at pan 10°" in page.text
    assert page.row("3")[3] == "-0.0060 ± 0.0030°"


def test_strings_from_the_file_are_escaped(tmp_path, capsys):
    doc = {"rotvis_calibration": 1, "created": HOSTILE, "simulated": {"scenario": HOSTILE},
           "cameras": {HOSTILE: {
               "image_size": [640, 480], "camera_matrix": [[500, 0, 320], [0, 500, 240],
                                                           [0, 0, 1]],
               "dist_coeffs": [0, 0, 0, 0, 0], "per_view_rms_px": {HOSTILE: 0.1},
               "rejected_views": {}, HOSTILE: HOSTILE}},
           "localization": {"frame": HOSTILE, "positions": {HOSTILE: {
               "xyz": [1, 2, 3], "std_mm": 0.1, "frames": 1, "rms_px": 0.1,
               "images": [HOSTILE]}}},
           HOSTILE: [HOSTILE]}
    calibration = tmp_path / "calibration.yaml"
    calibration.write_text(yaml.safe_dump(doc))
    out = tmp_path / "report.html"
    assert _run(["report", str(calibration), "-o", str(out)], capsys)[0] == 0
    raw = out.read_text(encoding="utf-8")
    assert "<script" not in raw
    page = _read(out)
    assert not page.tags("script")
    assert page.text.count(HOSTILE) >= 9  # shown, as text: not dropped
    assert page.row(f"cameras.{HOSTILE}.{HOSTILE}")[1] == HOSTILE


@pytest.mark.parametrize("content, words", [
    (None, "file not found"),
    ("cameras: [\n", "not valid YAML"),
    ("image_width: 640\ncamera_name: left\n", "not a rotvis calibration file"),
    ("rotvis_calibration: 7\n", "newer rotvis"),
])
def test_a_missing_or_bad_file_exits_2_and_writes_nothing(tmp_path, capsys, content, words):
    calibration = tmp_path / "calibration.yaml"
    if content is not None:
        calibration.write_text(content)
    out = tmp_path / "report.html"
    code, stdout, err = _run(["report", str(calibration), "-o", str(out)], capsys)
    assert code == 2 and words in err and stdout == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith("rotvis: error: ")
    assert not out.exists() and list(tmp_path.iterdir()) == ([calibration] if content else [])


def test_an_output_folder_that_does_not_exist_exits_2(calibrated, tmp_path, capsys):
    code, _, err = _run(["report", str(calibrated), "-o", str(tmp_path / "no" / "r.html")],
                        capsys)
    assert code == 2 and "the folder to write into does not exist" in err


def test_a_file_without_results_is_still_a_page(tmp_path, capsys):
    calibration = tmp_path / "calibration.yaml"
    calibration.write_text("rotvis_calibration: 1\n")
    assert _run(["report", str(calibration)], capsys)[0] == 0
    page = _read(tmp_path / "report.html")
    assert [tag for tag, _ in page.elements[:4]] == ["html", "head", "meta", "title"]
    assert not page.tags("h2") and not page.tags("svg")
    assert "The file holds no results yet." in page.text
    assert page.row("Images")[1] == "none marked as simulated"
    assert page.row("Written")[1] == "not stamped"
    reference = tmp_path / "distances.csv"
    reference.write_text("from,to,distance_mm\nP01,P02,100\n")
    code, _, err = _run(["report", str(calibration), "-o", str(tmp_path / "r.html"),
                         "--reference", str(reference)], capsys)
    assert code == 2 and "holds no localized positions" in err
    assert not (tmp_path / "r.html").exists()


def test_unknown_keys_are_shown_and_a_section_of_another_layout_refused(tmp_path, capsys):
    """Keys of other writers are listed as written; a section that is not laid out as a
    calibration's is refused in one line saying where (nothing else parses the file)."""
    doc = {"rotvis_calibration": 1,
           "offset": {"distance_mm": 81.5, "azimuth_deg": 18.9, "move_camera_mm": [-26, 0, -77],
                      "move_world_mm": {"dY": 26.4, "dZ": 77.1}, "operator": "A. N. Other"},
           "notes": {"lens": "12 mm", "temperature_c": 21.5}}
    text = calibration_report(calibration_from_document(doc, "test", None), "calibration.yaml")
    page = Page(text)
    assert page.problems == []
    assert re.findall(r"<h2>(.*?)</h2>", text)[-1] == "Other keys"
    assert page.row("offset.operator")[1] == "A. N. Other"
    assert page.row("lens")[1] == "12 mm" and page.row("temperature_c")[1] == "21.5"
    assert page.row("notes")[1] == "lens12 mmtemperature_c21.5"
    calibration = tmp_path / "calibration.yaml"
    calibration.write_text(yaml.safe_dump({**doc, "turntable": "both axes, by hand"}))
    code, _, err = _run(["report", str(calibration), "-o", str(tmp_path / "r.html")], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "calibration.yaml: turntable: must be a mapping" in err
    assert not (tmp_path / "r.html").exists()
