"""The on-board control loop, paced: a controller process that keeps the robot standing over the
UDP link at the robot's period (PD + gravity compensation computed online + the guard, eq. 11-13),
set up as a robot's computer would run it (`runtime.realtime`: its own process, SCHED_FIFO where
allowed, memory locked, the garbage collector out of the loop, every buffer allocated before it),
and measuring every period: how late it woke, how long the control law took, the round trip of
COMMAND → STATE, and watchdog trips. The figures are distributions (`LoopTiming`).

    python -m runtime.link.paced --port N --seconds 10 [--realtime] [--cpu 1] [--json OUT]

A period is late when its STATE did not come back within one period of the COMMAND (what a
controller whose `step` waits one period would have missed); the loop waits up to `REPLY_WAIT_S`
for it, so that the distribution shows how late. A watchdog trip (the robot damped because this
process was silent for its watchdog) is counted, and the robot reset to stand again.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from controllers.pd import pd_torque
from runtime.backend import CommandMode, JointCommand
from runtime.errors import GaitlabRuntimeError
from runtime.joint_control import gravity_compensation, safety_guard
from runtime.link import protocol
from runtime.link.auth import load_key
from runtime.link.protocol import StateFlags
from runtime.link.udp_backend import UdpBackend
from runtime.realtime import DEFAULT_PRIORITY, enter_realtime, garbage_collection_paused
from runtime.robot.model import Robot

REPLY_WAIT_S = 0.020
"""How long a period waits for its STATE before giving up (the robot's watchdog) [s]."""
SPIN_S = 0.0002
"""The last part of the wait before a period is spent polling the clock, not sleeping [s]."""
BINS_MS = (0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, math.inf)
"""Edges of the histograms [ms]."""
PERCENTILES = (50.0, 90.0, 99.0, 99.9, 100.0)


@dataclass(frozen=True)
class Distribution:
    """Percentiles [ms] and a histogram (counts per `BINS_MS` bin) of one timing."""

    percentiles_ms: dict[str, float]
    histogram: list[int]

    @classmethod
    def of(cls, seconds: np.ndarray) -> Distribution:
        ms = seconds * 1e3
        values = np.percentile(ms, PERCENTILES) if len(ms) else np.zeros(len(PERCENTILES))
        return cls(
            {f"p{p:g}": float(v) for p, v in zip(PERCENTILES, values, strict=True)},
            [int(c) for c in np.histogram(ms, bins=np.array(BINS_MS))[0]],
        )


@dataclass(frozen=True)
class LoopTiming:
    """What one paced run measured."""

    periods: int
    period_s: float
    setup: str
    """`RealtimeSetup.describe()`: scheduler, memory, CPUs, and what was refused."""
    realtime: bool
    """Run as a robot's computer would (`--realtime`); the scheduler it got is in `setup`."""
    late: int
    """Periods whose STATE did not come back within one period of the COMMAND."""
    no_reply: int
    """Of those, periods without a STATE within `REPLY_WAIT_S`."""
    watchdog_trips: int
    trip_times_s: list[float]
    """When each trip was seen, from the start of the run [s]."""
    round_trip: Distribution
    """COMMAND sent → STATE returned, of the periods that got one."""
    wake_late: Distribution
    """How long after its deadline each period started."""
    control_law: Distribution
    """PD + online gravity compensation + guard, each period."""
    link_stats: dict[str, int]

    @property
    def late_fraction(self) -> float:
        return self.late / self.periods if self.periods else 0.0

    def summary(self) -> str:
        rtt, wake, law = (d.percentiles_ms for d in (self.round_trip, self.wake_late, self.control_law))
        return (
            f"{self.periods} periods of {self.period_s * 1e3:g} ms ({self.setup})\n"
            f"  late (no STATE within one period) {self.late} ({100 * self.late_fraction:.2f} %), "
            f"{self.no_reply} without one within {REPLY_WAIT_S * 1e3:g} ms; watchdog trips {self.watchdog_trips}\n"
            f"  round trip  ms p50 {rtt['p50']:.3f}  p99 {rtt['p99']:.3f}  p99.9 {rtt['p99.9']:.3f}  max {rtt['p100']:.3f}\n"
            f"  woke late   ms p50 {wake['p50']:.3f}  p99 {wake['p99']:.3f}  p99.9 {wake['p99.9']:.3f}  max {wake['p100']:.3f}\n"
            f"  control law ms p50 {law['p50']:.4f}  p99 {law['p99']:.4f}  max {law['p100']:.4f}\n"
            f"  round-trip histogram over {list(BINS_MS)} ms: {self.round_trip.histogram}"
        )


def _sleep_until(deadline: float) -> None:
    remaining = deadline - time.perf_counter()
    if remaining > SPIN_S:
        time.sleep(remaining - SPIN_S)
    while time.perf_counter() < deadline:
        pass


def run_paced_stand(link: UdpBackend, robot: Robot, periods: int, setup: str, realtime: bool) -> LoopTiming:
    """Stand for `periods` periods of the robot, paced by this process's clock (see the module);
    with `realtime` the garbage collector is paused for the loop (the scheduling is the caller's)."""
    gravity, guard = gravity_compensation(robot), safety_guard(robot)
    q_d, zero = robot.q_standing_rad.copy(), np.zeros(robot.nq)
    kp, kd = robot.kp_Nm_per_rad, robot.kd_Nms_per_rad
    pd, tau_g, torque = np.zeros(robot.nq), np.zeros(robot.nq), np.zeros(robot.nq)
    wake, law, rtt = np.zeros(periods), np.zeros(periods), np.full(periods, np.nan)
    trips: list[float] = []
    period = link.period_s
    state = link.reset(q_d)
    with garbage_collection_paused() if realtime else contextlib.nullcontext():
        began = start = time.perf_counter()
        for k in range(periods):
            deadline = start + k * period
            _sleep_until(deadline)
            now = time.perf_counter()
            wake[k] = now - deadline
            gravity.torque_Nm(q_d, out=tau_g)
            pd_torque(q_d, zero, state.q_rad, state.qd_rad_s, kp, kd, out=pd)
            np.add(pd, tau_g, out=torque)
            guard.apply(q_d, state.q_rad, torque, torque, state.qd_rad_s)
            law[k] = time.perf_counter() - now
            fresh = link.step(JointCommand(k, CommandMode.TORQUE, torque))
            if fresh is None:
                continue
            state = fresh
            rtt[k] = link.last_round_trip_s if link.last_round_trip_s is not None else np.nan
            message = link.last_message
            if message is not None and message.flags & StateFlags.WATCHDOG:
                trips.append(time.perf_counter() - began)
                state = link.reset(q_d)
                start = time.perf_counter() - (k + 1) * period
    answered = rtt[np.isfinite(rtt)]
    no_reply = int(np.sum(~np.isfinite(rtt)))
    return LoopTiming(
        periods=periods,
        period_s=period,
        setup=setup,
        realtime=realtime,
        late=int(np.sum(answered > period)) + no_reply,
        no_reply=no_reply,
        watchdog_trips=len(trips),
        trip_times_s=trips,
        round_trip=Distribution.of(answered),
        wake_late=Distribution.of(wake),
        control_law=Distribution.of(law),
        link_stats=asdict(link.stats_snapshot()),
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m runtime.link.paced",
        description="The on-board control loop paced at the robot's period over the link, measured.",
    )
    parser.add_argument("--robot", default="tulip")
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--port", type=int, default=protocol.DEFAULT_PORT)
    parser.add_argument("--key-file", type=Path, help="link key (authenticated protocol)")
    parser.add_argument("--seconds", type=float, default=10.0, help="how long to stand [s]")
    parser.add_argument(
        "--realtime",
        action="store_true",
        help="as a robot's computer runs it: SCHED_FIFO where allowed, memory locked, the GC paused "
        "(without: a plain Python process, the baseline)",
    )
    parser.add_argument("--priority", type=int, default=DEFAULT_PRIORITY, help="SCHED_FIFO priority")
    parser.add_argument("--cpu", type=int, action="append", help="run on this CPU (repeatable)")
    parser.add_argument("--json", type=Path, help="write the figures here (JSON)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Exit 0, or 2 for bad arguments, robot, key or address."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exit_:
        return int(exit_.code or 0)
    from runtime.robot.model import load_robot

    if not 0 < args.seconds < math.inf:
        print(f"paced: error: --seconds must be a finite duration > 0, found {args.seconds}", file=sys.stderr)
        return 2
    try:
        robot = load_robot(args.robot)
        key = load_key(args.key_file) if args.key_file is not None else None
        if args.realtime:
            setup = enter_realtime(args.priority, args.cpu)
            description, realtime = setup.describe() + ", GC paused", True
        else:
            if args.cpu:
                os.sched_setaffinity(0, set(args.cpu))
            cpus = ",".join(map(str, sorted(os.sched_getaffinity(0))))
            description, realtime = f"plain process: SCHED_OTHER, GC on, CPUs {cpus}", False
        with UdpBackend(
            robot, (args.host, args.port), timeout_s=REPLY_WAIT_S, key=key, handshake_timeout_s=60.0
        ) as link:
            timing = run_paced_stand(link, robot, round(args.seconds / link.period_s), description, realtime)
    except GaitlabRuntimeError as error:
        print(f"paced: error: {error}", file=sys.stderr)
        return 2
    print(timing.summary(), flush=True)
    if args.json is not None:
        document = dict(asdict(timing), late_fraction=timing.late_fraction)
        args.json.write_text(json.dumps(document, indent=1, allow_nan=False) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
