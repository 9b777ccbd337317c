"""The results of a sweep as a table (one row per variant, in variant order), written as Parquet and
CSV, and the summary page. Only what the variants are and did goes in: no timings or worker names,
so the same sweep gives the same files on any executor."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from gaitlab.files import write_atomically
from gaitlab.sweep.journal import Record
from gaitlab.sweep.spec import Sweep

FIGURES = ("speed_m_s", "distance_m", "duration_s", "peak_torque_ratio", "static_margin_m", "zmp_margin_m")


def columns(sweep: Sweep, records: Sequence[Record]) -> dict[str, list[Any]]:
    """Column name → values: variant, the variables, status, pass/fail, the figures, robustness,
    the failed checks, the error, and `check.<name>` (worst value) for every check."""
    checks = list(dict.fromkeys(name for r in records for name in r.get("checks", {})))
    table: dict[str, list[Any]] = {"variant": [r["variant"] for r in records]}
    for name in sweep.names:
        table[name] = [r["variables"][name] for r in records]
    table["status"] = [r["status"] for r in records]
    table["passed"] = [r["status"] == "pass" for r in records]
    for figure in FIGURES:
        table[figure] = [r.get(figure) for r in records]
    if sweep.spec.robustness is not None:
        for key in ("rate", "low", "high", "trials"):
            table[f"robustness_{key}"] = [(r.get("robustness") or {}).get(key) for r in records]
    table["failed_checks"] = [" ".join(r.get("failed_checks", [])) for r in records]
    table["error"] = [r.get("error", "") for r in records]
    for name in checks:
        table[f"check.{name}"] = [r.get("checks", {}).get(name) for r in records]
    return table


def _csv(table: dict[str, list[Any]]) -> bytes:
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(table)
    for row in zip(*table.values(), strict=True):
        writer.writerow(["" if v is None else repr(v) if isinstance(v, float) else v for v in row])
    return text.getvalue().encode()


def _parquet(table: dict[str, list[Any]]) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    buffer = io.BytesIO()
    pq.write_table(pa.table(table), buffer)
    return buffer.getvalue()


def write_results(sweep: Sweep, records: Sequence[Record], out_dir: Path) -> Path:
    """results.parquet, results.csv and the summary page (index.html, its figures); the page's path."""
    from gaitlab.present.report.sweep import render_sweep

    table = columns(sweep, records)
    write_atomically(out_dir / "results.parquet", _parquet(table))
    write_atomically(out_dir / "results.csv", _csv(table))
    return render_sweep(sweep, records, table, out_dir)
