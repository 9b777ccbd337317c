"""Stability checks (paper §3): the CoM's ground projection and the full-dynamics ZMP inside the
support polygon."""

from __future__ import annotations

import numpy as np

from gaitlab.analysis import GaitAnalysis
from gaitlab.checks.result import CheckResult, at_least


def stability_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """`static_margin` (at least the required margin) and `zmp_margin` (at least the robot's
    `required_zmp_margin_m`: the ZMP excursion the plan leaves to the controller, 20 mm by default,
    what default gains are designed against).

    A plan whose ZMP merely stays inside the feet is not enough: TULip on 5 cm wide feet keeps 11 mm
    and falls when only static gravity is fed forward (tests/integration/test_narrow_feet.py)."""
    static = analysis.static_margin
    return [
        at_least(
            analysis,
            "static_margin",
            static.margin_m,
            required_margin_m,
            "m",
            "CoM ground projection inside the support polygon",
            f"edge {static.edge_index[int(np.argmin(static.margin_m))]}",
        ),
        zmp_margin_check(analysis, analysis.robot.required_zmp_margin_m),
    ]


def zmp_margin_check(analysis: GaitAnalysis, required_m: float) -> CheckResult:
    """`zmp_margin`: the full-dynamics ZMP inside the support polygon by `required_m` at every sample."""
    zmp = analysis.zmp_margin
    return at_least(
        analysis,
        "zmp_margin",
        zmp.margin_m,
        required_m,
        "m",
        "ZMP (full dynamics) inside the support polygon",
        f"edge {zmp.edge_index[int(np.argmin(zmp.margin_m))]}",
    )
