"""Every check family of `gaitlab check`, in the order their results are reported, and `run_checks`.

A family is a function (analysis, required static margin [m]) → its check results; adding a check
means adding it to a family, or a family to `FAMILIES`. A gait's `stability` picks its families: a
static gait keeps its CoM over the polygon and its gravity torque within the motors; a dynamic one
its ZMP, capture point, friction and inverse-dynamics torque (`gaitlab.checks.dynamic`).
"""

from __future__ import annotations

from collections.abc import Callable

from gaitlab.analysis import GaitAnalysis
from gaitlab.checks.chaining import chaining_checks
from gaitlab.checks.dynamic import dynamic_checks
from gaitlab.checks.feet import feet_checks
from gaitlab.checks.ik import ik_checks
from gaitlab.checks.limits import limit_checks, static_torque_checks
from gaitlab.checks.result import CheckResult, GaitReport
from gaitlab.checks.stability import stability_checks
from gaitlab.phases.schema import Stability

CheckFamily = Callable[[GaitAnalysis, float], list[CheckResult]]

FAMILIES: dict[Stability, tuple[CheckFamily, ...]] = {
    Stability.STATIC: (
        stability_checks,
        limit_checks,
        static_torque_checks,
        feet_checks,
        ik_checks,
        chaining_checks,
    ),
    Stability.DYNAMIC: (dynamic_checks, limit_checks, feet_checks, ik_checks, chaining_checks),
}


def run_checks(analysis: GaitAnalysis, required_margin_m: float | None = None) -> GaitReport:
    """Every check of `analysis`; `required_margin_m` overrides the gait's required static margin."""
    gait = analysis.gait
    required = gait.required_static_margin_m if required_margin_m is None else required_margin_m
    results = [result for family in FAMILIES[gait.stability] for result in family(analysis, required)]
    return GaitReport(gait.name, str(gait.source), tuple(results))
