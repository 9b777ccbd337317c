"""Benchmark: export of a 10 s gait at 1 kHz against a per-sample pinocchio + numpy CLIK loop,
in the same run (ratios, not wall-time assertions). Run with `make bench`."""

from __future__ import annotations

import os
import resource
import time
from pathlib import Path

from gaitlab.analysis import Analyser, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.export import build_table, encode_csv
from gaitlab.model.compiled import cache_directory
from gaitlab.phases.load import load_gait
from gaitlab.phases.trajectory import DEFAULT_RATE_HZ, sample
from runtime.table import encode_table
from tests.bench.timing import median_s
from tests.gaitlab.clik_reference import ReferenceClik

TEN_SECONDS = """robot: tulip
walk:
  steps: 3
  step_length_m: 0.10
  com_height_m: 0.62
  durations_s: {initial: 1.0, single_support: 2.0, double_support: 1.0, final: 1.0}
"""


def test_export_of_a_10s_gait(tmp_path: Path) -> None:
    path = tmp_path / "ten_seconds.yaml"
    path.write_text(TEN_SECONDS)
    gait = load_gait(path)
    analyser = analyser_for(gait)
    started = time.perf_counter()
    analysis = analyser.analyse(gait)  # first time: builds and compiles (or loads from the cache)
    first = time.perf_counter() - started
    samples = len(analysis.trajectory)

    def pipeline() -> None:
        analysis = analyser.analyse(load_gait(path))
        build_table(analysis, run_checks(analysis))

    pipeline_s = median_s(pipeline, 7)
    pipeline_cpu_s = median_s(pipeline, 7, time.process_time_ns)
    stages = _stages(path, analyser)
    ik_s = median_s(
        lambda: analyser.clik.solve(analysis.trajectory, analysis.robot.q_standing_rad, 50.0, 50.0), 7
    )
    reference = ReferenceClik(analysis.robot)
    trajectory = analysis.trajectory
    baseline_s = median_s(
        lambda: reference.run(
            trajectory.task,
            trajectory.task_rate,
            trajectory.stance_is_left,
            analysis.robot.q_standing_rad,
            (50.0, 50.0),
            1e-3,
        ),
        3,
    )
    table = build_table(analysis, run_checks(analysis))
    npz_s = median_s(lambda: encode_table(table), 5)
    csv_s = median_s(lambda: encode_csv(table), 3)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"\n10 s gait, {samples} samples at 1 kHz (cache: {cache_directory()})\n"
        f"  first analysis (build/compile or cache load)    {first * 1000:8.1f} ms\n"
        f"  load + trajectory + IK + all checks + table     {pipeline_s * 1000:8.1f} ms   (target 50 ms; CPU time "
        f"{pipeline_cpu_s * 1000:.1f} ms at a load average of {os.getloadavg()[0]:.1f})\n"
        f"  CLIK alone (compiled loop per stance run)       {ik_s * 1000:8.1f} ms\n"
        f"  baseline: per-sample pinocchio + numpy CLIK     {baseline_s * 1000:8.1f} ms\n"
        f"  ratio baseline / whole pipeline                 {baseline_s / pipeline_s:8.1f} x   (target >= 10)\n"
        f"  ratio baseline / CLIK alone                     {baseline_s / ik_s:8.1f} x\n"
        f"  write npz (encode)                              {npz_s * 1000:8.1f} ms\n"
        f"  write csv (encode)                              {csv_s * 1000:8.1f} ms\n"
        f"  peak resident memory                            {peak_mb:8.0f} MB   (target < 1024)\n"
        f"  ratio whole pipeline / 50 ms target             {pipeline_s / 0.050:8.2f} x\n"
        "  where the time goes (median of each stage alone):\n"
        + "\n".join(f"    {name:44s}  {seconds * 1000:8.1f} ms" for name, seconds in stages.items())
    )


def _stages(path: Path, analyser: Analyser) -> dict[str, float]:
    """Median time of each stage of the pipeline, alone [s]."""
    from gaitlab.checks.registry import FAMILIES

    gait = load_gait(path)
    analysis = analyser.analyse(gait)
    report = run_checks(analysis)
    required = gait.required_static_margin_m
    stages = {
        "load + validate the phase file": median_s(lambda: load_gait(path), 7),
        "trajectory (eq. 2, stitched)": median_s(lambda: sample(gait, DEFAULT_RATE_HZ), 7),
        "CLIK": median_s(
            lambda: analyser.clik.solve(analysis.trajectory, analysis.robot.q_standing_rad, 50.0, 50.0), 7
        ),
        "analysis (CoM, alpha, tau_g, ZMP, margins)": median_s(
            lambda: analyser.analyse_joints(gait, analysis.trajectory, analysis.ik, analysis.qdd_rad_s2), 7
        ),
    }
    for family in FAMILIES[gait.stability]:
        stages[f"checks: {family.__name__}"] = median_s(lambda family=family: family(analysis, required), 7)  # type: ignore[misc]
    stages["build the table"] = median_s(lambda: build_table(analysis, report), 7)
    return stages
