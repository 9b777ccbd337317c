"""`gaitlab report`: every shipped gait gets a page whose HTML is well formed, whose links and images
resolve to real, non-empty files on disk, and which headless Chromium renders to a non-blank page."""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import sys
from collections import Counter
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

import numpy as np
import pytest

from gaitlab.cli import main
from gaitlab.phases.load import load_gait
from gaitlab.present.report.build import ReportResult, _unique_slugs, build_report, write_report
from runtime.errors import InputError
from tests.paths import REPOSITORY
from tests.system_packages import apt_install

SHIPPED = REPOSITORY / "gaits" / "tulip"
GAITS = sorted(p.stem for p in SHIPPED.glob("*.yaml"))
SCREENSHOTS = REPOSITORY / "reports" / "screenshots"
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_INSTALL_TIMEOUT_S = 1200
SCREENSHOT_TIMEOUT_S = 180


class PageChecker(HTMLParser):
    """Collects tags, attributes and structural errors: every non-void element closed in order."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.stack: list[tuple[str, tuple[int, int]]] = []
        self.errors: list[str] = []
        self.tags: Counter[str] = Counter()
        self.links: list[tuple[str, str, str]] = []
        """(tag, attribute, value) of every href and src."""
        self.images: list[dict[str, str | None]] = []
        self.rows: list[dict[str, str | None]] = []
        self.doctype = False
        self.text: list[str] = []

    def handle_decl(self, decl: str) -> None:
        self.doctype |= decl.lower() == "doctype html"

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags[tag] += 1
        attributes = dict(attrs)
        for key in ("href", "src"):
            value = attributes.get(key)
            if value is not None:
                self.links.append((tag, key, value))
        if tag == "img":
            self.images.append(attributes)
        if tag == "tr":
            self.rows.append(attributes)
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))

    def handle_startendtag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag not in VOID:
            self.errors.append(f"<{tag}/> at {self.getpos()}: only void elements may self-close")
        self.handle_starttag(tag, attrs)

    def handle_endtag(self, tag: str) -> None:
        if tag in VOID:
            self.errors.append(f"</{tag}> at {self.getpos()}: void elements have no end tag")
        elif not self.stack:
            self.errors.append(f"</{tag}> at {self.getpos()} closes nothing")
        elif self.stack[-1][0] != tag:
            opened, where = self.stack[-1]
            self.errors.append(f"</{tag}> at {self.getpos()} while <{opened}> from {where} is open")
        else:
            self.stack.pop()

    def handle_data(self, data: str) -> None:
        self.text.append(data)


def parse_page(page: Path) -> PageChecker:
    """Parse `page`, asserting a balanced, complete HTML document."""
    checker = PageChecker()
    checker.feed(page.read_text(encoding="utf-8"))
    checker.close()
    assert not checker.errors, f"{page.name}: " + "; ".join(checker.errors)
    assert not checker.stack, f"{page.name}: unclosed {[tag for tag, _ in checker.stack]}"
    assert checker.doctype, f"{page.name}: no <!DOCTYPE html>"
    for tag in ("html", "head", "body", "title"):
        assert checker.tags[tag] == 1, f"{page.name}: {checker.tags[tag]} <{tag}> elements"
    return checker


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) [px] from a PNG's IHDR chunk."""
    head = path.read_bytes()[:24]
    assert head[:8] == PNG_SIGNATURE, f"{path} is not a PNG"
    width, height = struct.unpack(">II", head[16:24])
    return int(width), int(height)


def assert_page_resolves(page: Path) -> PageChecker:
    """Parse a page and check that every href and src is a relative path to an existing file, and
    that every image is a non-empty PNG of the size the page says."""
    checker = parse_page(page)
    assert checker.tags["script"] == 0 and checker.tags["iframe"] == 0
    for tag, key, value in checker.links:
        parsed = urlparse(value)
        assert not parsed.scheme and not parsed.netloc, f"{page.name}: <{tag} {key}={value!r}> is not local"
        target = page.parent / unquote(parsed.path)
        assert target.is_file(), f"{page.name}: <{tag} {key}={value!r}> → {target} is missing"
        assert target.stat().st_size > 0, f"{page.name}: {target} is empty"
    for image in checker.images:
        assert image.get("alt"), f"{page.name}: <img src={image.get('src')!r}> has no alt text"
        target = page.parent / unquote(str(image["src"]))
        assert target.suffix == ".png"
        assert target.stat().st_size > 5000, f"{target} is suspiciously small"
        assert png_size(target) == (int(str(image["width"])), int(str(image["height"])))
    return checker


@pytest.fixture(scope="module")
def fast_report(tmp_path_factory: pytest.TempPathFactory) -> ReportResult:
    """Every shipped behaviour (not the primitives under gaits/tulip/primitives/), without simulation."""
    return write_report(
        [SHIPPED / f"{name}.yaml" for name in GAITS],
        tmp_path_factory.mktemp("report"),
        simulate=False,
        jobs=2,
    )


@pytest.fixture(scope="module")
def simulated_report(tmp_path_factory: pytest.TempPathFactory) -> ReportResult:
    """The walk, played in MuJoCo too."""
    return write_report([SHIPPED / "walk_forward.yaml"], tmp_path_factory.mktemp("simulated"))


def test_every_shipped_gait_gets_a_page(fast_report: ReportResult) -> None:
    assert [g.gait for g in fast_report.gaits] == GAITS
    assert fast_report.passed
    for gait in fast_report.gaits:
        checker = assert_page_resolves(fast_report.index.parent / gait.page)
        sources = {Path(unquote(str(image["src"]))).name for image in checker.images}
        assert sources == {
            "top_view.png",
            "margins.png",
            "joint_angles.png",
            "joint_velocities.png",
            "static_torques.png",
            "alpha.png",
        }
        text = " ".join(checker.text)
        assert "--no-simulate" in text and "retiming" not in text.lower()
        assert gait.simulation is None and gait.duration_s > 0


def test_index_links_every_page(fast_report: ReportResult) -> None:
    checker = assert_page_resolves(fast_report.index)
    pages = {unquote(value) for tag, _, value in checker.links if tag == "a"}
    assert pages == {f"{name}.html" for name in GAITS}
    assert sum(1 for row in checker.rows if row.get("class") == "pass") == len(GAITS)
    walk = next(g for g in fast_report.gaits if g.gait == "walk_forward")
    assert walk.planned_distance_m == pytest.approx(1.1, abs=0.01)
    assert walk.mean_speed_m_s == pytest.approx(walk.planned_distance_m / walk.duration_s)
    assert walk.worst_static_margin_m >= walk.required_static_margin_m
    assert 0 < walk.static_torque_ratio <= 1


def test_pages_navigate_in_index_order(fast_report: ReportResult) -> None:
    folder = fast_report.index.parent
    first, second = fast_report.gaits[0], fast_report.gaits[1]
    links = [value for tag, _, value in parse_page(folder / first.page).links if tag == "a"]
    assert links == ["index.html", second.page]
    links = [value for tag, _, value in parse_page(folder / second.page).links if tag == "a"]
    assert links == ["index.html", first.page, fast_report.gaits[2].page]


def test_simulated_page_reports_the_playback(simulated_report: ReportResult) -> None:
    (walk,) = simulated_report.gaits
    assert walk.simulation is not None and walk.passed
    assert walk.simulation.ok and not walk.simulation.fell
    assert walk.simulation.distance_m is not None and walk.simulation.distance_m >= 1.0
    assert walk.simulation.planned_distance_m == pytest.approx(walk.planned_distance_m)
    page = simulated_report.index.parent / walk.page
    checker = assert_page_resolves(page)
    names = {Path(unquote(str(image["src"]))).name for image in checker.images}
    assert {"sim_path.png", "sim_joints.png"} <= names
    text = " ".join(checker.text)
    for figure in (
        "distance walked",
        "heading change",
        "tracking error",
        "torque peak",
        "torque ≥ 95 % of the limit",
        "foot slip",
        "falls",
    ):
        assert figure in text
    assert walk.simulation.torque_saturation_share == () and "no joint in any sample" in text
    index = assert_page_resolves(simulated_report.index)
    assert "sim distance [m]" in index.text


def test_failing_checks_are_highlighted(tmp_path: Path) -> None:
    out = tmp_path / "report"
    assert (
        main(
            [
                "report",
                str(SHIPPED / "stand.yaml"),
                "--out",
                str(out),
                "--no-simulate",
                "--required-margin",
                "1.0",
            ]
        )
        == 1
    )
    checker = assert_page_resolves(out / "stand.html")
    classes = [row.get("class") for row in checker.rows]
    assert "fail" in classes and "pass" in classes
    html = (out / "stand.html").read_text()
    assert '<tr class="fail"><td><code>static_margin</code></td><td class="status">FAIL</td>' in html
    index = assert_page_resolves(out / "index.html")
    assert [row.get("class") for row in index.rows][1:] == ["fail"]


def test_report_command_passes_on_the_shipped_stand(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["report", str(SHIPPED / "stand.yaml"), "--out", str(tmp_path), "--no-simulate"]) == 0
    captured = capsys.readouterr()
    assert str(tmp_path / "index.html") in captured.out
    assert "stand: checks pass" in captured.err


def test_bad_input_is_refused_before_anything_is_written(tmp_path: Path) -> None:
    broken = tmp_path / "broken.yaml"
    broken.write_text("robot: tulip\nwalk: {steps: many}\n")
    out = tmp_path / "report"
    with pytest.raises(InputError) as refused:
        build_report([SHIPPED / "stand.yaml", broken], out, simulate=False)
    assert "broken.yaml" in str(refused.value)
    assert not out.exists()
    with pytest.raises(InputError, match="no such file"):
        build_report([tmp_path / "missing.yaml"], out)


def test_repeated_gait_names_get_distinct_pages(tmp_path: Path) -> None:
    assert _unique_slugs(["a", "a", "index", "b/c", "A"]) == ["a", "a-2", "index-2", "b_c", "A-3"]
    for folder in ("one", "two"):
        (tmp_path / folder).mkdir()
        shutil.copy(SHIPPED / "stand.yaml", tmp_path / folder / "stand.yaml")
    index = build_report([tmp_path / "one", tmp_path / "two"], tmp_path / "report", simulate=False)
    links = [value for tag, _, value in assert_page_resolves(index).links if tag == "a"]
    assert links == ["stand.html", "stand-2.html"]


def test_same_input_gives_the_same_files(tmp_path: Path) -> None:
    first = build_report([SHIPPED / "stand.yaml"], tmp_path / "first", simulate=False).parent
    second = build_report([SHIPPED / "stand.yaml"], tmp_path / "second", simulate=False).parent
    files = sorted(p.relative_to(first) for p in first.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(second) for p in second.rglob("*") if p.is_file())
    for relative in files:
        assert (first / relative).read_bytes() == (second / relative).read_bytes(), relative
    assert not [p for p in first.rglob("*.tmp")], "temporary files left behind"


def test_files_are_readable_by_others_under_the_usual_umask(tmp_path: Path) -> None:
    previous = os.umask(0o022)
    try:
        index = build_report([SHIPPED / "stand.yaml"], tmp_path, simulate=False)
    finally:
        os.umask(previous)
    for path in (index, tmp_path / "stand.html", tmp_path / "stand" / "top_view.png"):
        assert path.stat().st_mode & 0o777 == 0o644, path


def test_importing_the_report_does_not_import_matplotlib() -> None:
    code = "import sys, gaitlab.present.report.build, gaitlab.present.report.plots; print('matplotlib' in sys.modules)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "False"


# --------------------------------------------------------------------------------------------------
# Headless Chromium screenshot


@pytest.fixture(scope="session")
def chromium() -> Path:
    """Debian's chromium: used when installed, else installed with apt-get (needs root)."""
    found = shutil.which("chromium")
    if found:
        return Path(found)
    if CHROMIUM.exists():
        return CHROMIUM
    apt_install("chromium", CHROMIUM_INSTALL_TIMEOUT_S)
    assert CHROMIUM.exists(), "apt-get installed chromium but /usr/bin/chromium is missing"
    return CHROMIUM


def screenshot(browser: Path, page: Path, out: Path, profile: Path, height_px: int = 2400) -> None:
    command = [
        str(browser),
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        f"--screenshot={out}",
        f"--window-size=1280,{height_px}",
        page.resolve().as_uri(),
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=SCREENSHOT_TIMEOUT_S)
    assert done.returncode == 0, f"chromium failed ({done.returncode}):\n{done.stderr[-3000:]}"


@pytest.mark.slow
def test_headless_chromium_renders_a_gait_page(
    simulated_report: ReportResult, chromium: Path, tmp_path: Path
) -> None:
    import matplotlib.image

    page = simulated_report.index.parent / simulated_report.gaits[0].page
    out = tmp_path / "page.png"
    screenshot(chromium, page, out, tmp_path / "profile")
    assert out.is_file() and out.stat().st_size > 50_000
    assert png_size(out) == (1280, 2400)
    pixels = matplotlib.image.imread(out)[..., :3]
    assert float(pixels.var()) > 0.01, "the screenshot is blank"
    not_white = float(np.mean(np.any(pixels < 0.9, axis=-1)))
    assert not_white > 0.05, f"only {100 * not_white:.1f} % of the screenshot is not white"
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    kept = SCREENSHOTS / f"{simulated_report.gaits[0].gait}.png"
    shutil.copyfile(out, kept)
    print(f"screenshot: {kept}")


SHORT_DYNAMIC_WALK = """robot: tulip
stability: dynamic
walk:
  steps: 5
  step_length_m: 0.14
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.48
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
"""


def test_a_dynamic_walk_page_plots_speed_against_step_length(tmp_path: Path) -> None:
    """A dynamic walk straight ahead, simulated: its page shows the sweep of its step length (issue 15),
    and the sweep's planned speeds are the closed form (steps − 1) · step length / duration (the timing
    stays the file's); the static walk's page has no such plot (`test_simulated_page_reports_the_playback`)."""
    from gaitlab.dynamic.sweep import step_length_sweep
    from gaitlab.present.report.build import SWEEP_FRACTIONS

    source = tmp_path / "short_dynamic_walk.yaml"
    source.write_text(SHORT_DYNAMIC_WALK)
    result = write_report([source], tmp_path / "report")
    (walk,) = result.gaits
    page = result.index.parent / walk.page
    checker = assert_page_resolves(page)
    alts = {Path(unquote(str(image["src"]))).name: image["alt"] for image in checker.images}
    assert alts.get("sim_speed_sweep.png") == "mean speed against step length, planned and in MuJoCo"
    assert "Line: planned mean speed" in " ".join(checker.text)
    lengths = [round(f * 0.14, 4) for f in SWEEP_FRACTIONS]
    points = step_length_sweep(source, lengths, simulate=False)
    duration = load_gait(source).duration_s
    planned = [p for p in points if p.planned_speed_m_s is not None]
    assert len(planned) >= len(lengths) // 2
    for point in planned:
        assert point.planned_speed_m_s == pytest.approx(4 * point.step_length_m / duration, rel=1e-6)
