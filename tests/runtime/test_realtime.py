"""The control loop set up as on a robot (`runtime.realtime`), and measured under a CPU load the
test starts (stress-ng, from `make setup`): the loop and the sim server each in its own process,
real-time where the system allows it, the figures reported as distributions. Short here (a few
seconds); `tests/bench/test_bench_loop.py` measures 10 s against the plain-process baseline.
No assertion on how late: the figures are printed, the test checks that they are measured."""

from __future__ import annotations

import gc
import os
import subprocess
import sys
import weakref
from pathlib import Path

from runtime.link.paced import BINS_MS, PERCENTILES
from runtime.realtime import garbage_collection_paused
from tests.runtime.link_server import paced_run, stress_load

CHILD = """
import os, sys
from runtime.realtime import enter_realtime
setup = enter_realtime(int(sys.argv[1]), lock_memory=False)
print(setup.realtime, os.sched_getscheduler(0) == os.SCHED_FIFO)
print(setup.describe())
"""


def _enter(priority: int) -> list[str]:
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(priority)], capture_output=True, text=True, check=True, timeout=60
    )
    return done.stdout.splitlines()


def test_real_time_scheduling_is_what_the_setup_says() -> None:
    """In a child process (this one keeps its scheduling): SCHED_FIFO where allowed, and the setup
    says which; a priority the system refuses is reported with what to change, not raised."""
    said, got = _enter(10)[0].split()
    assert said == got
    refused = _enter(100)  # beyond SCHED_FIFO's 1…99
    assert refused[0] == "False False"
    assert "SCHED_FIFO 100 refused" in refused[2] and "CAP_SYS_NICE" in refused[2]


def test_garbage_collection_is_out_of_the_loop() -> None:
    class Node:
        pass

    with garbage_collection_paused():
        assert not gc.isenabled()
        cycle = Node()
        cycle.me = cycle  # type: ignore[attr-defined]
        alive = weakref.ref(cycle)
        del cycle
        assert alive() is not None  # a cycle waits: no collection inside
    assert gc.isenabled()
    gc.collect()
    assert alive() is None


def test_the_loop_under_a_cpu_load_reports_its_timing(tmp_path: Path) -> None:
    seconds = 2.0
    with stress_load(seconds + 60) as load:
        figures = paced_run(seconds, realtime=True, json_out=tmp_path / "loop.json")
        assert load.poll() is None, "the load ended before the measurement"
    print("\n" + figures["printed"])
    periods = figures["periods"]
    assert periods == round(seconds / figures["period_s"])
    assert figures["realtime"] is True
    assert ("SCHED_FIFO" in figures["setup"]) != ("not real-time" in figures["setup"])
    for name in ("round_trip", "wake_late", "control_law"):
        percentiles = list(figures[name]["percentiles_ms"].values())
        assert len(percentiles) == len(PERCENTILES) and percentiles == sorted(percentiles)
        assert len(figures[name]["histogram"]) == len(BINS_MS) - 1
    assert sum(figures["wake_late"]["histogram"]) == periods
    assert sum(figures["round_trip"]["histogram"]) == periods - figures["no_reply"]
    assert 0 <= figures["late"] <= periods and figures["watchdog_trips"] == len(figures["trip_times_s"])
    assert figures["link_stats"]["sent"] >= periods
    assert os.sched_getscheduler(0) != os.SCHED_FIFO  # the test process itself stays as it was
