"""The robustness section of a gait's page: the tables of `gaitlab robustness --json` files given to
`gaitlab report --robustness`, open loop against stabilized, for the gait's own table and its
retimed one (`<gait>_retimed`, `gaitlab retime`)."""

from __future__ import annotations

from collections.abc import Sequence
from html import escape as _e

from gaitlab.robustness import Sweep, sweep_rows
from runtime.sim.perturbation_kinds import PERTURBATIONS

RETIMED = "_retimed"
"""What `gaitlab retime` appends to a gait's name for its table."""


def sweeps_of(gait: str, sweeps: Sequence[Sweep]) -> tuple[Sweep, ...]:
    """The sweeps of `gait`'s table and of its retimed table."""
    return tuple(s for s in sweeps if s.table in (gait, gait + RETIMED))


def robustness_section(gait: str, sweeps: Sequence[Sweep], given: bool) -> str:
    """The section's HTML: one table per table swept, or a note saying how to get one (`given`: files
    were passed to the report, none of them about this gait)."""
    if not sweeps:
        why = (
            "none of the robustness files given to the report has a sweep of this gait's table"
            if given
            else "the report was built without robustness files"
        )
        return (
            f'<p class="note">No robustness measured for this gait: {_e(why)}. Measure it with '
            f"<code>gaitlab robustness {_e(gait)}.table.npz --json {_e(gait)}.robustness.json</code> "
            f"(or the retimed table, <code>{_e(gait + RETIMED)}.table.npz</code>) and build the report "
            "with <code>--robustness FILE</code>.</p>"
        )
    parts = [
        "<p>Each perturbation alone, stepped in magnitude until the table fails in MuJoCo (a fall, or "
        "an end more than 0.10 m or 15° off the plan): the hardest value each controller holds "
        "(“≥” where no value tried failed), and the balance acceptance bar for the stabilizer "
        "(docs/balance.md). “-”: not swept.</p>"
    ]
    for table in dict.fromkeys(s.table for s in sweeps):
        rows = []
        for row in sweep_rows(sweeps, table):
            css = "" if row.meets_bar is not False else ' class="fail"'
            rows.append(
                f"<tr{css}><td><code>{_e(row.kind)}</code></td><td>{_e(PERTURBATIONS[row.kind].description)}</td>"
                f'<td class="number">{_e(row.open_loop)}</td><td class="number">{_e(row.stabilized)}</td>'
                f"<td>{_e(row.verdict)}</td></tr>"
            )
        parts.append(
            f'<h3 id="robustness-{_e(table)}"><code>{_e(table)}</code></h3>\n<table class="robustness">\n'
            "<tr><th>perturbation</th><th>what</th><th>open loop holds</th><th>stabilized holds</th>"
            "<th>bar (stabilized)</th></tr>\n" + "\n".join(rows) + "\n</table>"
        )
    return "\n".join(parts)
