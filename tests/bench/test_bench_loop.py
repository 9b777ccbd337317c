"""Benchmark: the on-board control loop (`runtime.link.paced`, PD stand with gravity computed online
over the link against the sim server, each in its own process) for 10 s at 1 kHz under a CPU stress
load the test starts (`stress-ng --cpu 0`, one busy worker per CPU), twice in the same run: as a
plain Python process (the baseline: normal priority, garbage collector on) and as a robot's computer
runs it (SCHED_FIFO where allowed, memory locked, GC paused, loop and server on their own CPUs).
Late packets (no STATE within one period), watchdog trips and the distributions of round trip and
wake-up lateness for both, and their ratio (target: < 1 % late with the real-time setup).
Run with `make bench`."""

from __future__ import annotations

from pathlib import Path

from tests.runtime.link_server import paced_run, stress_load

SECONDS = 10.0


def test_control_loop_under_a_cpu_load(tmp_path: Path) -> None:
    runs = {}
    with stress_load(2 * SECONDS + 120):
        for name, realtime in (("plain", False), ("realtime", True)):
            runs[name] = paced_run(SECONDS, realtime, tmp_path / f"{name}.json")
    plain, realtime = runs["plain"], runs["realtime"]
    lines = [f"\ncontrol loop, {SECONDS:g} s at 1 kHz under stress-ng --cpu 0 (one busy worker per CPU)"]
    for name, figures in runs.items():
        lines.append(f"-- {name}:\n{figures['printed'].rstrip()}")
    ratio = plain["late_fraction"] / realtime["late_fraction"] if realtime["late_fraction"] else float("inf")
    lines.append(
        f"late packets: plain {100 * plain['late_fraction']:.2f} %, real-time {100 * realtime['late_fraction']:.2f} % "
        f"(target < 1 %); ratio plain / real-time {ratio:.1f}x; watchdog trips plain {plain['watchdog_trips']}, "
        f"real-time {realtime['watchdog_trips']}"
    )
    print("\n".join(lines))
