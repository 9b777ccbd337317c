"""The HTML of the report: one page per gait and the index, plain HTML and CSS that open from disk."""

from __future__ import annotations

import html
from collections.abc import Sequence
from pathlib import Path
from urllib.parse import quote

import numpy as np

from gaitlab import __version__
from gaitlab.analysis import GaitAnalysis
from gaitlab.checks.result import GaitReport, Status
from gaitlab.phases.gait import Gait
from gaitlab.phases.trajectory import phase_start_times_s
from gaitlab.present.report.robustness import robustness_section
from gaitlab.present.report.summary import INDEX, SATURATED, GaitSummary, Image, Job

_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       margin: 0 auto; max-width: 1200px; padding: 0 16px 48px; color: #1d1d1f; line-height: 1.4; }
nav { padding: 10px 0; border-bottom: 1px solid #ddd; margin-bottom: 8px; font-size: 0.95em; }
nav a { margin-right: 18px; }
h1 { margin: 12px 0 4px; }
h2 { margin-top: 32px; border-bottom: 1px solid #ddd; padding-bottom: 4px; }
p.description { margin-top: 0; color: #444; }
table { border-collapse: collapse; margin: 8px 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 4px 8px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.number { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.facts th { width: 220px; }
tr.fail td { background: #fde2e2; }
tr.fail td.status { color: #a40000; font-weight: bold; }
td.status { font-weight: bold; color: #126b12; }
td.saturated { background: #fff1c2; font-weight: bold; }
span.badge { display: inline-block; padding: 2px 10px; border-radius: 4px; font-size: 0.55em;
             vertical-align: middle; color: white; }
span.badge.badge-pass { background: #1f8a1f; }
span.badge.badge-fail { background: #c62828; }
span.fail { color: #a40000; font-weight: bold; }
span.pass { color: #126b12; font-weight: bold; }
figure { margin: 12px 0 20px; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
p.note { color: #555; font-style: italic; }
figcaption { color: #555; font-size: 0.9em; max-width: 1100px; }
footer { margin-top: 40px; color: #777; font-size: 0.85em; }
"""


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _href(relative: str) -> str:
    return _e(quote(relative))


def _document(title: str, body: str) -> str:
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{_e(title)}</title>\n<style>{_CSS}</style>\n</head>\n<body>\n{body}\n"
        f"<footer>gaitlab {_e(__version__)} — <code>gaitlab report</code></footer>\n</body>\n</html>\n"
    )


def _verdict(passed: bool) -> str:
    return '<span class="pass">pass</span>' if passed else '<span class="fail">FAIL</span>'


def _facts(rows: Sequence[tuple[str, str]]) -> str:
    """A two-column table; values are HTML already (escape them before)."""
    cells = "\n".join(f"<tr><th>{_e(k)}</th><td>{v}</td></tr>" for k, v in rows)
    return f'<table class="facts">\n{cells}\n</table>'


def _figure_html(image: Image) -> str:
    width, height = image.size_px
    return (
        f'<figure>\n<img src="{_href(image.file)}" alt="{_e(image.alt)}" width="{width}" height="{height}">\n'
        f"<figcaption>{_e(image.caption)}</figcaption>\n</figure>"
    )


def _degrees(angle_rad: float) -> str:
    """A signed angle in degrees to 0.1 deg, without a "-0.0"."""
    value = round(float(np.degrees(angle_rad)), 1)
    return f"{value + 0.0:+.1f}"


def _number(value: float, digits: int = 4) -> str:
    return f"{value:.{digits}g}" if np.isfinite(value) else _e(str(value))


def _check_table(report: GaitReport) -> str:
    rows = []
    for r in report.results:
        failed = r.status is Status.FAIL
        where = f"t = {r.where.time_s:.3f} s, phase {r.where.phase_index} “{r.where.phase_name}”"
        if r.where.detail:
            where += f"; {r.where.detail}"
        rows.append(
            f'<tr class="{"fail" if failed else "pass"}"><td><code>{_e(r.name)}</code></td>'
            f'<td class="status">{"FAIL" if failed else "pass"}</td>'
            f'<td class="number">{_number(r.worst)}</td><td class="number">{_number(r.limit)}</td>'
            f"<td>{_e(r.unit)}</td><td>{_e(where)}</td><td>{_e(r.description)}</td></tr>"
        )
    header = (
        "<tr><th>check</th><th>status</th><th>worst</th><th>limit</th><th>unit</th>"
        "<th>where (worst sample)</th><th>what</th></tr>"
    )
    return "<table>\n" + header + "\n" + "\n".join(rows) + "\n</table>"


def _phase_table(gait: Gait) -> str:
    rows = [
        f'<tr><td class="number">{i}</td><td>{_e(p.name)}</td><td>{_e(p.kind.value)}</td>'
        f'<td>{_e(p.stance.value)}</td><td class="number">{start:.3f}</td>'
        f'<td class="number">{p.duration_s:.3f}</td></tr>'
        for i, (p, start) in enumerate(zip(gait.phases, phase_start_times_s(gait), strict=True))
    ]
    header = "<tr><th>#</th><th>phase</th><th>kind</th><th>stance foot</th><th>start [s]</th><th>duration [s]</th></tr>"
    return "<table>\n" + header + "\n" + "\n".join(rows) + "\n</table>"


def _simulation_section(summary: GaitSummary, job: Job, images: Sequence[Image]) -> str:
    if not job.simulate:
        return "<p>Not simulated (report built with <code>--no-simulate</code>).</p>"
    if summary.simulation_refused:
        return f'<p><span class="fail">Not played:</span> {_e(summary.simulation_refused)}</p>'
    sim = summary.simulation
    if sim is None:  # simulate asked for, neither played nor refused: a bug
        raise RuntimeError(f"{summary.gait}: no simulation result")
    if sim.displacement_xy_m is None or sim.distance_m is None:
        walked = "no ground truth"
    else:
        error = float(
            np.hypot(
                sim.displacement_xy_m[0] - sim.planned_xy_m[0], sim.displacement_xy_m[1] - sim.planned_xy_m[1]
            )
        )
        walked = (
            f"{sim.distance_m:.3f} m (dx {sim.displacement_xy_m[0]:+.3f}, dy {sim.displacement_xy_m[1]:+.3f}); "
            f"planned {sim.planned_distance_m:.3f} m (dx {sim.planned_xy_m[0]:+.3f}, dy {sim.planned_xy_m[1]:+.3f}); "
            f"off by {error:.3f} m"
        )
    slip = (
        "no ground truth"
        if sim.max_slip_m is None
        else f"{1000 * sim.max_slip_m:.1f} mm (worst per loaded contact)"
    )
    rows = [
        ("verdict", _verdict(sim.ok)),
        ("distance walked", _e(walked)),
        (
            "heading change",
            _e(
                f"{_degrees(sim.heading_change_rad)} deg (planned {_degrees(sim.planned_heading_change_rad)} deg)"
            ),
        ),
        ("tracking error", _e(f"{np.degrees(sim.tracking_rms_rad):.3f} deg RMS over the leg joints")),
        (
            "torque peak",
            _e(f"{100 * sim.torque_peak_ratio:.0f} % of the motor limit ({sim.torque_peak_joint})")
            + (
                ' — <span class="fail">saturated: the guard clipped the command to the limit</span>'
                if sim.torque_peak_ratio >= SATURATED
                else ""
            ),
        ),
        (
            "torque ≥ 95 % of the limit",
            _e(
                ", ".join(f"{name} {100 * share:.1f} %" for name, share in sim.torque_saturation_share)
                + " of the samples"
            )
            if sim.torque_saturation_share
            else "no joint in any sample",
        ),
        ("foot slip", _e(slip)),
        ("falls", '<span class="fail">FELL</span>' if sim.fell else "none"),
        ("safety events", _e("; ".join(sim.safety_events)) if sim.safety_events else "none"),
        (
            "simulated",
            _e(f"{sim.duration_s:.2f} s incl. a 1 s start-up ramp, {sim.real_time_factor:.1f}× real time"),
        ),
    ]
    body = [
        "<p>The exported joint table, read back and validated as <code>gaitlab play</code> does, played in "
        "MuJoCo at 1 kHz with PD control and gravity compensation (headless).</p>",
        _facts(rows),
    ]
    body.extend(_figure_html(image) for image in images)
    return "\n".join(body)


def render_gait_page(
    job: Job, analysis: GaitAnalysis, report: GaitReport, summary: GaitSummary, images: Sequence[Image]
) -> str:
    """The HTML page of one gait."""
    gait, trajectory = analysis.gait, analysis.trajectory
    by_name = {Path(image.file).stem: image for image in images}
    nav = [f'<a href="{_href(INDEX)}">↑ all gaits</a>']
    if job.previous:
        nav.append(f'<a href="{_href(job.previous[0])}">← {_e(job.previous[1])}</a>')
    if job.following:
        nav.append(f'<a href="{_href(job.following[0])}">{_e(job.following[1])} →</a>')
    failed = ", ".join(summary.failed_checks)
    dx, dy = summary.planned_xy_m
    facts = _facts(
        [
            ("checks", _verdict(summary.checks_passed) + (_e(f" ({failed})") if failed else "")),
            ("robot", _e(analysis.robot.name)),
            ("phase file", f"<code>{_e(gait.source)}</code>"),
            ("source sha256", f"<code>{_e(gait.source_sha256[:16])}…</code>"),
            (
                "duration",
                _e(
                    f"{gait.duration_s:.3f} s, {len(gait.phases)} phases, {len(trajectory)} samples at {trajectory.rate_hz:g} Hz"
                ),
            ),
            (
                "planned displacement",
                _e(
                    f"{summary.planned_distance_m:.3f} m (dx {dx:+.3f} m, dy {dy:+.3f} m), "
                    f"heading {_degrees(summary.planned_heading_change_rad)} deg; "
                    f"mean speed {summary.mean_speed_m_s:.3f} m/s"
                ),
            ),
            (
                "static margin",
                _e(
                    f"worst {1000 * summary.worst_static_margin_m:.1f} mm, required {1000 * summary.required_static_margin_m:.1f} mm"
                    if gait.dynamic is None
                    else f"worst {1000 * summary.worst_static_margin_m:.1f} mm, not required (a dynamic gait)"
                ),
            ),
            (
                "ZMP margin",
                _e(
                    f"worst {1000 * summary.worst_zmp_margin_m:.1f} mm, required ≥ "
                    f"{0 if gait.dynamic is None else 1000 * (gait.dynamic.zmp_margin_m or 0):.0f} mm"
                ),
            ),
            (
                "peak static torque" if gait.dynamic is None else "peak torque (inverse dynamics)",
                _e(f"{100 * summary.static_torque_ratio:.0f} % of the motor limit"),
            ),
        ]
    )
    simulation_images = [image for image in images if Path(image.file).stem.startswith("sim_")]
    badge = "pass" if summary.passed else "fail"
    sections = [
        "<nav>" + " ".join(nav) + "</nav>",
        f'<h1>{_e(gait.name)} <span class="badge badge-{badge}">{badge.upper()}</span></h1>',
        f'<p class="description">{_e(gait.description)}</p>',
        facts,
        '<h2 id="checks">Checks</h2>',
        _check_table(report),
        '<h2 id="top-view">Top view</h2>',
        _figure_html(by_name["top_view"]),
        '<h2 id="margins">Stability margins</h2>',
        _figure_html(by_name["margins"]),
        '<h2 id="joint-angles">Joint angles</h2>',
        _figure_html(by_name["joint_angles"]),
        '<h2 id="static-torques">Static torques</h2>'
        if gait.dynamic is None
        else '<h2 id="static-torques">Torques fed forward (inverse dynamics)</h2>',
        _figure_html(by_name["static_torques"]),
        '<h2 id="joint-velocities">Joint velocities</h2>',
        _figure_html(by_name["joint_velocities"]),
        '<h2 id="alpha">Gravity-compensation blend α</h2>',
        _figure_html(by_name["alpha"]),
        '<h2 id="simulation">Simulation (MuJoCo)</h2>',
        _simulation_section(summary, job, simulation_images),
        '<h2 id="robustness">Robustness (MuJoCo, open loop and stabilized)</h2>',
        robustness_section(gait.name, job.robustness, job.robustness_given),
        '<h2 id="phases">Phases</h2>',
        _phase_table(gait),
    ]
    return _document(f"{gait.name} — gaitlab report", "\n".join(sections))


def render_index(summaries: Sequence[GaitSummary], simulated: bool) -> str:
    """The index page: one row per gait, linked to its page."""
    header = [
        "gait",
        "verdict",
        "checks",
        "duration [s]",
        "planned distance [m]",
        "mean speed [m/s]",
        "heading change [deg]",
        "worst static margin [mm] (required)",
        "worst ZMP margin [mm]",
        "peak |τ_g| / limit",
    ]
    if simulated:
        header += ["sim distance [m]", "sim heading [deg]", "sim torque peak / limit", "sim"]
    rows = []
    for s in summaries:
        cells = [
            f'<td><a href="{_href(s.page)}">{_e(s.gait)}</a></td>',
            f'<td class="status">{"pass" if s.passed else "FAIL"}</td>',
            f"<td>{_verdict(s.checks_passed)}{_e(' (' + ', '.join(s.failed_checks) + ')') if s.failed_checks else ''}</td>",
            f'<td class="number">{s.duration_s:.2f}</td>',
            f'<td class="number">{s.planned_distance_m:.3f}</td>',
            f'<td class="number">{s.mean_speed_m_s:.3f}</td>',
            f'<td class="number">{_degrees(s.planned_heading_change_rad)}</td>',
            f'<td class="number">{1000 * s.worst_static_margin_m:.1f} ({1000 * s.required_static_margin_m:.1f})</td>',
            f'<td class="number">{1000 * s.worst_zmp_margin_m:.1f}</td>',
            f'<td class="number">{s.static_torque_ratio:.2f}</td>',
        ]
        if simulated:
            sim = s.simulation
            if sim is None:
                cells += ['<td colspan="4"><span class="fail">not played</span> (see the page)</td>']
            else:
                distance = "–" if sim.distance_m is None else f"{sim.distance_m:.3f}"
                saturated = "number saturated" if sim.torque_peak_ratio >= SATURATED else "number"
                state = (
                    '<span class="fail">FELL</span>'
                    if sim.fell
                    else '<span class="fail">safety event</span>'
                    if sim.safety_events
                    else '<span class="pass">ok</span>'
                )
                cells += [
                    f'<td class="number">{distance}</td>',
                    f'<td class="number">{_degrees(sim.heading_change_rad)}</td>',
                    f'<td class="{saturated}">{sim.torque_peak_ratio:.2f}</td>',
                    f"<td>{state}</td>",
                ]
        rows.append(f'<tr class="{"pass" if s.passed else "fail"}">' + "".join(cells) + "</tr>")
    passed = sum(s.passed for s in summaries)
    intro = (
        f"<p>{len(summaries)} gait(s), {passed} passing"
        + (
            "; each table also played in MuJoCo (PD + gravity compensation)."
            if simulated
            else "; not simulated (<code>--no-simulate</code>)."
        )
        + " Mean speed is the planned distance over the duration"
        + ("; a yellow torque peak means the command hit the motor limit" if simulated else "")
        + ".</p>"
    )
    table = (
        "<table>\n<tr>"
        + "".join(f"<th>{_e(h)}</th>" for h in header)
        + "</tr>\n"
        + "\n".join(rows)
        + "\n</table>"
    )
    return _document("gaitlab report", f"<h1>gaitlab report</h1>\n{intro}\n{table}")
