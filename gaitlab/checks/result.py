"""What a check says: its worst value against its limit, where that occurs, pass or fail; and the
helpers that find the worst sample of a series."""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from gaitlab.analysis import GaitAnalysis


class Status(enum.StrEnum):
    PASS = "pass"
    FAIL = "fail"
    NOT_APPLICABLE = "not_applicable"
    """The check does not apply to this kind of motion (its description says why); it does not fail."""


@dataclass(frozen=True)
class Where:
    """Where a check's worst value occurs."""

    time_s: float
    phase_index: int
    phase_name: str
    detail: str = ""


@dataclass(frozen=True)
class CheckResult:
    """One check: its worst value against its limit, in `unit`."""

    name: str
    status: Status
    worst: float
    limit: float
    unit: str
    where: Where
    description: str


@dataclass(frozen=True)
class GaitReport:
    """All checks of one gait."""

    gait: str
    source: str
    results: tuple[CheckResult, ...]

    @property
    def passed(self) -> bool:
        return all(result.status is not Status.FAIL for result in self.results)

    def to_dict(self) -> dict[str, object]:
        return {
            "gait": self.gait,
            "source": self.source,
            "passed": self.passed,
            "checks": [asdict(r) for r in self.results],
        }


def report_from_dict(data: dict[str, Any], source: str) -> GaitReport:
    """The report `GaitReport.to_dict` gave (as a table's metadata carries it; strict JSON writes a
    limit that is off, or a value that does not apply, as null: read back as inf)."""

    def number(value: float | None) -> float:
        return math.inf if value is None else float(value)

    results = tuple(
        CheckResult(
            **{
                **c,
                "status": Status(c["status"]),
                "where": Where(**c["where"]),
                "worst": number(c["worst"]),
                "limit": number(c["limit"]),
            }
        )
        for c in data.get("checks", [])
    )
    return GaitReport(str(data.get("gait", "")), source, results)


def where(analysis: GaitAnalysis, k: int, detail: str = "") -> Where:
    """Sample `k` of the gait as a `Where`: its time, phase, and a detail."""
    trajectory = analysis.trajectory
    index = int(trajectory.phase_index[k])
    return Where(float(trajectory.time_s[k]), index, analysis.gait.phases[index].name, detail)


def at_least(
    analysis: GaitAnalysis,
    name: str,
    values: np.ndarray,
    limit: float,
    unit: str,
    description: str,
    detail: str = "",
) -> CheckResult:
    """Pass when every sample of `values` is at least `limit` (NaN is the worst; +inf: not applicable)."""
    ranked = np.where(np.isnan(values), -np.inf, values)
    k = int(np.argmin(ranked))
    worst = float(values[k])
    ok = not np.isnan(values).any() and worst >= limit
    return CheckResult(
        name, Status.PASS if ok else Status.FAIL, worst, limit, unit, where(analysis, k, detail), description
    )


def ratio_at_most_one(
    analysis: GaitAnalysis, name: str, values: np.ndarray, limits: np.ndarray, unit: str, description: str
) -> CheckResult:
    """Pass when |values| / limits (samples × joints) stays at most 1; names the worst joint."""
    ratio = np.abs(values) / limits
    return worst_ratio(
        name,
        ratio,
        values,
        limits,
        unit,
        description,
        analysis.robot.joint_names,
        lambda k, d: where(analysis, k, d),
    )


def worst_ratio(
    name: str,
    ratio: np.ndarray,
    values: np.ndarray,
    limits: np.ndarray,
    unit: str,
    description: str,
    joint_names: tuple[str, ...],
    where_of: Callable[[int, str], Where],
) -> CheckResult:
    """Pass when `ratio` (samples × joints; NaN the worst) stays at most 1; names the worst joint, its
    value of `values` against `limits` in `unit`, and where (`where_of(sample, detail)`)."""
    ratio = np.where(np.isnan(ratio), np.inf, ratio)
    k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = float(ratio[k, j])
    detail = f"{joint_names[int(j)]}: {values[k, j]:+.3f} {unit} of ±{limits[j]:.3f}"
    return CheckResult(
        name,
        Status.PASS if worst <= 1.0 else Status.FAIL,
        worst,
        1.0,
        "ratio",
        where_of(int(k), detail),
        description,
    )
