"""Benchmark: a 10 s dynamic walk from phase file to checked table, against today's static pipeline
(a 10 s static walk) in the same run: ratios, not wall-time assertions. Run with `make bench`."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from gaitlab.analysis import analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.dynamic.analysis import CONTRACTION_BOUND, CORRECTION_TOLERANCE_M, correction_step
from gaitlab.dynamic.plan import PlannedMotion
from gaitlab.export import build_table
from gaitlab.phases.load import load_gait
from tests.bench.test_bench_export import TEN_SECONDS
from tests.bench.timing import median_s

GAITS = Path(__file__).resolve().parents[2] / "gaits"
BAR_S = 0.100
"""The issue's bar: phase file to checked table of the 10 s dynamic walk, warm [s] (CPU time of this
process, which other processes on a shared machine inflate less than wall time; reported, not asserted)."""

TEN_SECONDS_DYNAMIC = """robot: tulip
stability: dynamic
dynamic: {com_bounce_m: 0.025, com_bounce_phase: 0.25}
walk:
  steps: 19
  step_length_m: 0.20
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.48
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
"""


def _pipeline(path: Path) -> None:
    gait = load_gait(path)
    analysis = analyser_for(gait).analyse(gait)
    build_table(analysis, run_checks(analysis))


def test_dynamic_walk_to_a_checked_table(tmp_path: Path) -> None:
    static, dynamic = tmp_path / "ten_seconds.yaml", tmp_path / "ten_seconds_dynamic.yaml"
    static.write_text(TEN_SECONDS)
    dynamic.write_text(TEN_SECONDS_DYNAMIC)
    started = time.perf_counter()
    _pipeline(static)
    _pipeline(dynamic)  # first time: builds and compiles (or loads from the cache)
    first = time.perf_counter() - started
    gait = load_gait(dynamic)
    analysis = analyser_for(gait).analyse(gait)
    assert analysis.dynamics is not None and run_checks(analysis).passed
    load_s = median_s(lambda: load_gait(dynamic), 7)
    analyse_s = median_s(lambda: analyser_for(gait).analyse(gait), 7)
    static_s = median_s(lambda: _pipeline(static), 7)
    dynamic_s = median_s(lambda: _pipeline(dynamic), 7)
    cpu = time.process_time_ns
    static_cpu_s, dynamic_cpu_s = (
        median_s(lambda: _pipeline(static), 7, cpu),
        median_s(lambda: _pipeline(dynamic), 7, cpu),
    )
    met = "met" if dynamic_cpu_s <= BAR_S else "NOT met"
    measured = analysis.dynamics.correction_rounds + (
        0 if analysis.dynamics.correction_change_is_bound else 1
    )
    print(
        f"\n10 s walks, 1 kHz tables (first run with compilation or cache load: {first * 1000:.0f} ms; "
        f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)\n"
        f"  static  (eq. 2):  load + IK + checks + table          {static_s * 1000:8.1f} ms"
        f"   (CPU time {static_cpu_s * 1000:.1f} ms)\n"
        f"  dynamic ({gait.duration_s:.2f} s): load + plan + correction + checks + table {dynamic_s * 1000:8.1f} ms"
        f"   (CPU time {dynamic_cpu_s * 1000:.1f} ms)\n"
        f"    of which load + pendulum plan                   {load_s * 1000:8.1f} ms\n"
        f"    of which correction ({analysis.dynamics.correction_rounds} replans, {measured} CLIK + ZMP rounds) + analysis"
        f" {analyse_s * 1000:8.1f} ms\n"
        f"  ratio dynamic / static                            {dynamic_s / static_s:8.2f} x"
        f"   (CPU time {dynamic_cpu_s / static_cpu_s:.2f} x)\n"
        f"  bar: the dynamic walk in at most {BAR_S * 1000:.0f} ms of CPU time, warm: {met} "
        f"({dynamic_cpu_s * 1000:.1f} ms, {dynamic_cpu_s / BAR_S:.2f} x the bar; the static pipeline of this "
        f"run takes {static_cpu_s / BAR_S:.2f} x it)"
    )


def test_the_correction_round_left_out_would_have_confirmed_every_shipped_plan() -> None:
    """Every shipped dynamic gait: the change the round left out (`CONTRACTION_BOUND`) would have
    measured on the final plan, against the tolerance and the bound reported in its place."""
    print(
        f"\nthe correction round left out, run on the final plan (tolerance {CORRECTION_TOLERANCE_M * 1e3} mm)"
    )
    contractions = []
    for path in sorted(GAITS.glob("*/**/*_dynamic.yaml")):
        gait = load_gait(path)
        analysis = analyser_for(gait).analyse(gait)
        dynamics, motion = analysis.dynamics, analysis.gait.motion
        assert dynamics is not None and isinstance(motion, PlannedMotion)
        measured = float(np.abs(correction_step(analyser_for(gait), analysis.gait, motion, 1000.0)).max())
        line = f"  {path.relative_to(GAITS)!s:48s} rounds {dynamics.correction_rounds}  "
        if dynamics.correction_change_is_bound:
            contraction = measured / (dynamics.correction_change_m / CONTRACTION_BOUND)
            contractions.append(contraction)
            line += (
                f"left out: bound {dynamics.correction_change_m * 1e3:.3f} mm, measured {measured * 1e3:.3f} mm "
                f"(contraction {contraction:.2f}, bound {CONTRACTION_BOUND})"
            )
        else:
            line += f"none left out: measured {measured * 1e3:.3f} mm"
        print(line)
        assert measured < CORRECTION_TOLERANCE_M
        assert measured <= dynamics.correction_change_m
    print(
        f"  {len(contractions)} gaits stopped on the bound; largest contraction {max(contractions, default=0):.2f}"
    )
