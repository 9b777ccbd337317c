"""The summary page of a sweep (`gaitlab sweep`, index.html in its folder): what was swept, how many
variants pass, margin against speed, the passing region of the two variables that matter most, and the passing variants
fastest first, each linked to its phase file (and table), so that a designer can pick one."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from gaitlab.files import write_atomically
from gaitlab.present.report import plots
from gaitlab.present.report.html import _document, _e, _facts, _figure_html, _href
from gaitlab.present.report.summary import Image
from gaitlab.sweep.journal import Record
from gaitlab.sweep.spec import Sweep

SHOWN = 50
"""Passing variants listed on the page (all are in results.csv)."""


def _numbers(values: Sequence[Any]) -> np.ndarray:
    return np.array([np.nan if v is None else float(v) for v in values])


def _region_variables(sweep: Sweep, passed: np.ndarray) -> tuple[str, str] | None:
    """The two varied variables whose values change the pass fraction most (the largest spread of
    the fraction of passing variants between their values), in spec order."""
    spreads = {}
    for k, name in enumerate(sweep.names):
        values = np.array([v[k] for v in sweep.variants], dtype=float)
        distinct = np.unique(values)
        if len(distinct) > 1:
            fractions = [passed[values == value].mean() for value in distinct]
            spreads[name] = max(fractions) - min(fractions)
    if len(spreads) < 2:
        return None
    top = sorted(spreads, key=lambda name: -spreads[name])[:2]
    first, second = sorted(top, key=sweep.names.index)
    return first, second


def _figures(
    sweep: Sweep, records: Sequence[Record], table: dict[str, list[Any]], out_dir: Path
) -> list[Image]:
    passed = np.array(table["passed"], dtype=bool)
    ran = np.array([s != "error" for s in table["status"]])
    required = [r["required_static_margin_m"] for r in records if "required_static_margin_m" in r]
    speed, margin = _numbers(table["speed_m_s"]), _numbers(table["static_margin_m"])
    images = []
    drawn = plots.margin_against_speed(speed[ran], margin[ran], passed[ran], required[0] if required else 0.0)
    write_atomically(out_dir / "figures" / "margin_speed.png", drawn[0])
    images.append(
        Image(
            "figures/margin_speed.png",
            drawn[1],
            "worst static margin against speed",
            "Every variant that could be analysed: its worst static margin against its mean speed (planned "
            "distance over duration). Green: passes every check; red: fails one. Dashed: the required margin.",
        )
    )
    region = _region_variables(sweep, passed)
    if region is not None:
        x, y = (np.array(table[name], dtype=float) for name in region)
        drawn = plots.passing_region(x, y, passed, region[0], region[1])
        write_atomically(out_dir / "figures" / "passing_region.png", drawn[0])
        images.append(
            Image(
                "figures/passing_region.png",
                drawn[1],
                f"passing region of {region[0]} and {region[1]}",
                f"At each value pair of {region[0]} and {region[1]} (the two variables that change the "
                "outcome most): the fraction of variants, over the other variables, that pass every check; "
                "variants refused at load count as failing.",
            )
        )
    return images


def _passing_table(sweep: Sweep, records: Sequence[Record]) -> str:
    passing = sorted((r for r in records if r["status"] == "pass"), key=lambda r: -r["speed_m_s"])
    head = "".join(f"<th>{_e(n)}</th>" for n in sweep.names)
    robust = sweep.spec.robustness is not None
    rows = []
    for r in passing[:SHOWN]:
        cells = "".join(f'<td class="number">{r["variables"][n]:.4g}</td>' for n in sweep.names)
        link = f'<a href="{_href("variants/" + r["variant"] + ".yaml")}">{_e(r["variant"])}</a>'
        survival = ""
        if robust:
            rb = r.get("robustness") or {}
            survival = (
                f'<td class="number">{100 * rb["rate"]:.0f} % [{100 * rb["low"]:.0f}, {100 * rb["high"]:.0f}]</td>'
                if rb
                else "<td></td>"
            )
        rows.append(
            f"<tr><td>{link}</td>{cells}<td class='number'>{1000 * r['speed_m_s']:.1f}</td>"
            f"<td class='number'>{r['duration_s']:.1f}</td><td class='number'>{1000 * r['static_margin_m']:.1f}</td>"
            f"<td class='number'>{100 * (r['peak_torque_ratio'] or 0):.0f} %</td>{survival}</tr>"
        )
    extra = "<th>survival (95 %)</th>" if robust else ""
    return (
        f"<table><tr><th>variant</th>{head}<th>speed [mm/s]</th><th>duration [s]</th>"
        f"<th>static margin [mm]</th><th>peak torque / limit</th>{extra}</tr>\n"
        + "\n".join(rows)
        + "\n</table>"
    )


def render_sweep(sweep: Sweep, records: Sequence[Record], table: dict[str, list[Any]], out_dir: Path) -> Path:
    """Write index.html and its figures into `out_dir`; the page's path."""
    statuses = Counter(r["status"] for r in records)
    failed = Counter(name for r in records for name in r.get("failed_checks", []))
    passing = [r for r in records if r["status"] == "pass"]
    fastest = max(passing, key=lambda r: r["speed_m_s"]) if passing else None
    facts = [
        ("base phase file", _e(sweep.base_path.name)),
        ("variables", _e(", ".join(sweep.names))),
        ("variants", str(len(records))),
        ("pass every check", f"{statuses['pass']} ({100 * statuses['pass'] / max(1, len(records)):.0f} %)"),
        ("fail a check", str(statuses["fail"])),
        ("refused or failed to run", str(statuses["error"])),
        ("checks failed most", _e(", ".join(f"{n} ({c})" for n, c in failed.most_common(4))) or "none"),
        (
            "fastest passing",
            _e(f"{fastest['variant']}: {1000 * fastest['speed_m_s']:.1f} mm/s") if fastest else "none",
        ),
        ("results", '<a href="results.csv">results.csv</a>, <a href="results.parquet">results.parquet</a>'),
    ]
    figures = "\n".join(_figure_html(image) for image in _figures(sweep, records, table, out_dir))
    errors = Counter(r.get("error", "") for r in records if r["status"] == "error")
    error_list = "".join(f"<li>{count} × {_e(text)}</li>" for text, count in errors.most_common(5))
    body = (
        f"<h1>Sweep of {_e(sweep.gait_name)}</h1>\n{_facts(facts)}\n<h2>Figures</h2>\n{figures}\n"
        f"<h2>Passing variants, fastest first</h2>\n<p>The {min(SHOWN, len(passing))} fastest of "
        f"{len(passing)}; every variant is in results.csv.</p>\n{_passing_table(sweep, records)}\n"
        + (f"<h2>Refused or failed</h2>\n<ul>{error_list}</ul>\n" if error_list else "")
    )
    page = out_dir / "index.html"
    write_atomically(page, _document(f"sweep of {sweep.gait_name}", body).encode())
    return page
