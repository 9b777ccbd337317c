"""Benchmark (long): speed against step length of the shipped dynamic walk forward, each step length
planned, checked and played in MuJoCo, held to the bars of a certified walk. Run with `make bench`."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gaitlab.dynamic.sweep import format_sweep, step_length_sweep

WALK = Path(__file__).resolve().parents[2] / "gaits" / "tulip" / "walk_forward_dynamic.yaml"


def test_speed_against_step_length() -> None:
    points = step_length_sweep(WALK, np.round(np.arange(0.10, 0.2701, 0.02), 3))
    print(f"\n{WALK.name}: speed against step length (period and everything else as in the file)")
    print(format_sweep(points))
    certified = [p for p in points if p.meets_bars]
    assert certified, "no step length meets the bars"
    fastest = max(certified, key=lambda p: p.simulated_speed_m_s or 0.0)
    print(f"  fastest certified: {fastest.step_length_m:.3f} m steps, {fastest.simulated_speed_m_s:.3f} m/s")
