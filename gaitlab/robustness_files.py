"""Robustness sweeps as JSON files: written by `gaitlab robustness --json OUT`, read back by
`gaitlab report --robustness OUT` (each gait's page shows its tables' sweeps).

The file is a list of sweeps, each `{table, kind, unit, stabilized, held, meets_bar, points}`, a
point `{value, survived, reason, fell, displacement_error_m, heading_error_rad, detail}` (values in
the kind's display unit; a distance or heading error that could not be measured is null). `held`,
`meets_bar`, `survived` and `reason` are derived from the points and recomputed when read.
"""

from __future__ import annotations

import math
from dataclasses import asdict
from pathlib import Path

from pydantic import TypeAdapter, ValidationError

from gaitlab import strict_json
from gaitlab.robustness import Sweep, SweepPoint, TrialOutcome
from runtime.config import StrictModel
from runtime.errors import InputError
from runtime.sim.perturbation_kinds import PERTURBATIONS


def sweeps_to_json(sweeps: list[Sweep]) -> list[dict[str, object]]:
    """The sweeps as plain data (`--json`)."""
    return [
        {
            "table": s.table,
            "kind": s.kind,
            "unit": PERTURBATIONS[s.kind].unit,
            "stabilized": s.stabilized,
            "held": s.held,
            "meets_bar": s.meets_bar,
            "points": [
                {"value": p.value, "survived": not p.failed, "reason": p.reason, **asdict(p.outcome)}
                for p in s.points
            ],
        }
        for s in sweeps
    ]


class _PointRecord(StrictModel):
    value: float
    survived: bool
    reason: str
    fell: bool
    displacement_error_m: float | None
    heading_error_rad: float | None
    detail: str


class _SweepRecord(StrictModel):
    table: str
    kind: str
    unit: str
    stabilized: bool
    held: float | None
    meets_bar: bool | None
    points: list[_PointRecord]


_FILE = TypeAdapter(list[_SweepRecord])


def read_sweeps(path: Path) -> list[Sweep]:
    """The sweeps of a `gaitlab robustness --json` file; InputError naming the file and the field
    for anything else (a Monte Carlo file, an unknown kind, a unit that is not the kind's)."""
    try:
        data = strict_json.loads_strict(path.read_bytes())
    except OSError as error:
        raise InputError.single(path, f"cannot read the robustness file: {error.strerror}") from None
    except ValueError as error:
        raise InputError.single(path, f"not JSON: {error}") from None
    try:
        records = _FILE.validate_python(data)
    except ValidationError as error:
        first = error.errors(include_url=False)[0]
        where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in first["loc"]).lstrip(".")
        raise InputError.single(
            path,
            f"not a robustness sweep file (`gaitlab robustness --json`, sweeps): {first['msg']}",
            field=where,
        ) from None
    sweeps = []
    for index, record in enumerate(records):
        kind = PERTURBATIONS.get(record.kind)
        if kind is None or record.unit != kind.unit:
            expected = f"a kind of {', '.join(PERTURBATIONS)}" if kind is None else f"unit '{kind.unit}'"
            found = f"kind '{record.kind}'" if kind is None else f"unit '{record.unit}'"
            raise InputError.single(
                path,
                f"expected {expected}, found {found}",
                field=f"[{index}].{'kind' if kind is None else 'unit'}",
            )
        points = [
            SweepPoint(
                p.value,
                TrialOutcome(
                    p.fell,
                    math.inf if p.displacement_error_m is None else p.displacement_error_m,
                    math.inf if p.heading_error_rad is None else p.heading_error_rad,
                    p.detail,
                ),
            )
            for p in record.points
        ]
        sweeps.append(Sweep(record.table, record.kind, record.stabilized, points))
    return sweeps
