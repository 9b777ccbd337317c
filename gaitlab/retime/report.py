"""The retime report a designer reads: original and retimed duration per phase, what limits each."""

from __future__ import annotations

import math

import numpy as np

from gaitlab.retime.constraints import CONSTRAINT_NAMES
from gaitlab.retime.gait import RetimeResult


def format_retime_report(result: RetimeResult) -> str:
    """Original vs retimed duration per phase, and the constraint that limits each."""
    excursion = (
        f"{result.zmp_excursion_m * 1000:.0f} mm" if math.isfinite(result.zmp_excursion_m) else "unlimited"
    )
    lines = [
        f"{result.gait}: {result.original_duration_s:.3f} s -> {result.retimed_duration_s:.3f} s "
        f"({result.speedup:.2f}x faster); ZMP margin {result.required_zmp_margin_m * 1000:.1f} mm, "
        f"ZMP-CoM excursion {excursion} ({result.zmp_model} model); {result.gridpoints} gridpoints, "
        f"{result.attempts} attempt(s); dynamics {result.coefficients_s * 1000:.0f} ms + toppra "
        f"{result.toppra_s * 1000:.0f} ms, total {result.seconds:.2f} s",
        f"  {'#':>2s} {'phase':24s} {'kind':15s} {'stance':6s} {'orig [s]':>8s} {'new [s]':>8s} "
        f"{'speedup':>7s}  {'limited by':12s} % of grid intervals (velocity/acceleration/torque/zmp/excursion)",
    ]
    for i, p in enumerate(result.phases):
        total = max(1, sum(p.active.values()))
        shares = "/".join(f"{100 * p.active.get(name, 0) / total:.0f}" for name in CONSTRAINT_NAMES)
        notes = []
        if p.limit_scale != 1.0:
            notes.append(f"limits x{p.limit_scale:.3f}")
        if p.zmp_margin_m != result.required_zmp_margin_m:
            notes.append(f"ZMP margin {p.zmp_margin_m * 1000:.1f} mm")
        if p.zmp_excursion_m != result.zmp_excursion_m:
            notes.append(f"excursion {p.zmp_excursion_m * 1000:.1f} mm")
        tightened = f"  [tightened: {', '.join(notes)}]" if notes else ""
        if p.discretization != "interpolation":
            tightened += f"  [{p.discretization}]"
        lines.append(
            f"  {i:2d} {p.name:24s} {p.kind:15s} {p.stance:6s} {p.original_duration_s:8.3f} "
            f"{p.retimed_duration_s:8.3f} {p.speedup:6.2f}x  {p.limiting:12s} "
            f"{shares if not p.hold else '-'}{tightened}"
        )
    for i, p in enumerate(result.phases):
        if p.kept:
            lines.append(f"  phase {i} '{p.name}' keeps its designed timing: {p.kept}")
    if result.limits is not None:
        limits = result.limits
        margin = np.nanmin(limits.zmp_margin_m) if not np.isnan(limits.zmp_margin_m).all() else math.nan
        lines.append(
            f"  on the {len(limits.zmp_margin_m)} exported samples: speed {limits.velocity_ratio.max():.3f}, "
            f"acceleration {limits.acceleration_ratio.max():.3f}, torque {limits.torque_ratio.max():.3f} "
            f"of their limits (the torque's: the gait's max_torque_fraction of it); ZMP margin >= {margin * 1000:.1f} mm, "
            f"|ZMP - CoM| <= {np.nanmax(limits.zmp_excursion_m) * 1000:.1f} mm"
        )
    if not result.passed:
        lines.append(f"  NO TABLE: {result.message}")
    return "\n".join(lines)
