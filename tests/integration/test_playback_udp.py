"""The hardware path: a walk played over the UDP link against a `gaitlab sim-server` process goes as
far as the same walk played in-process (within 5 %); with the stabilizer, bit for bit the in-process
walk, and a sensor that goes missing or stuck over the link turns it off with its warning."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from runtime.balance.loop import BalanceLoop
from runtime.link.udp_backend import UdpBackend
from runtime.playback import planned_displacement, play_on
from runtime.player import Player
from runtime.robot.model import Robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.playback import play_on_mujoco
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY
from tests.runtime.link_server import START_TIMEOUT_S, Server, patient_backend, running_server


def test_udp_walk_matches_the_in_process_walk(exported_tables: Path, tulip: Robot) -> None:
    tables = load_sequence([exported_tables / "walk_backward.table.npz"], tulip, 0.001)
    in_process = play_on_mujoco(tulip, tables)
    server = subprocess.Popen(
        # a generous watchdog: this test is about the walk, and CI machines stall Python for >20 ms
        [sys.executable, "-m", "runtime.sim.sim_server", "--port", "0", "--watchdog-ms", "2000"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert server.stdout is not None
        banner = server.stdout.readline()
        port = int(re.search(r"listening on [\d.]+:(\d+)", banner).group(1))  # type: ignore[union-attr]
        backend = UdpBackend(tulip, ("127.0.0.1", port), timeout_s=0.05)  # lockstep with the simulation
        try:
            over_udp = play_on(tulip, backend, tables, None)
        finally:
            backend.close()
        output, _ = server.communicate(timeout=60)
    finally:
        server.kill()
    moved = re.search(r"moved dx ([-+\d.]+) m, dy ([-+\d.]+) m", output)
    assert moved is not None, output
    udp_xy = np.array([float(moved.group(1)), float(moved.group(2))])
    assert in_process.displacement_xy_m is not None
    local = np.linalg.norm(in_process.displacement_xy_m)
    print(
        f"walk_backward: in-process {local:.4f} m, over UDP {np.linalg.norm(udp_xy):.4f} m, stats {backend.stats}"
    )
    assert not over_udp.fell and not over_udp.safety_events
    assert abs(np.linalg.norm(udp_xy) - local) <= 0.05 * local


# The stabilizer over the link: `gaitlab play --backend udp` against a sim server, each in its own
# process, the force sensors and the IMU crossing the link in every STATE.

STABILIZED_WALK = "walk_forward_short"


def _server_moved(output: str) -> np.ndarray:
    """The sim server's ground truth on exit: the soles' midpoint since the last reset [m]."""
    moved = re.search(r"moved dx ([-+\d.]+) m, dy ([-+\d.]+) m", output)
    assert moved is not None, output
    return np.array([float(moved.group(1)), float(moved.group(2))])


def _finished(server: Server) -> str:
    """The rest of the server's standard output once a BYE has ended it."""
    server.process.wait(START_TIMEOUT_S)
    assert server.process.stdout is not None
    return server.process.stdout.read()


def test_the_stabilized_walk_over_udp_is_the_in_process_walk(exported_tables: Path, tulip: Robot) -> None:
    """Lockstep over real sockets: the stabilizer reads the same sensors (forces, IMU) and sends the
    same torques as in-process, bit for bit, and the walk goes as far as planned (2 %), no fall."""
    tables = load_sequence([exported_tables / f"{STABILIZED_WALK}.table.npz"], tulip, tulip.control_period_s)
    sim = MujocoSim(tulip)
    local = Player(tulip, sim, balance=BalanceLoop.of(tulip)).play(tables, ground_truth=sim.ground_truth)
    with running_server("--watchdog-ms", "2000") as server:
        backend = patient_backend(tulip, server.address)
        try:
            over_udp = Player(tulip, backend, balance=BalanceLoop.of(tulip)).play(tables)
        finally:
            backend.close()
        moved = _server_moved(_finished(server))
    dx, dy, _ = planned_displacement(tables)
    planned = math.hypot(dx, dy)
    print(
        f"{STABILIZED_WALK} stabilized: over UDP {np.linalg.norm(moved):.4f} m of {planned:.4f} m planned, "
        f"link {backend.stats}"
    )
    assert not over_udp.fell and not over_udp.safety_events and not over_udp.balance_warnings
    assert backend.stats.timeouts == 0
    log, reference = over_udp.log, local.log
    assert len(log.time_s) == len(reference.time_s)
    weight = pin.computeTotalMass(tulip.pinocchio_floating_base) * 9.81
    carried = float(np.mean(log.foot_force_N[over_udp.reference.ramp_rows :].sum(axis=1)))
    assert abs(carried - weight) < 0.05 * weight, (
        f"the touch sensors carried {carried:.0f} N of {weight:.0f} N"
    )
    for name in ("foot_force_N", "quat_torso_wxyz", "q_rad", "tau_sent_Nm"):
        assert np.array_equal(getattr(log, name), getattr(reference, name)), name
    assert abs(np.linalg.norm(moved) - planned) <= 0.02 * planned


def _play_over_udp(table: Path, server: Server, *options: str) -> subprocess.CompletedProcess[str]:
    """`gaitlab play TABLE --backend udp --stabilizer` in its own process against `server`."""
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "gaitlab",
            "play",
            str(table),
            "--backend",
            "udp",
            "--port",
            str(server.port),
            "--state-timeout-ms",
            "2000",  # lockstep: the server answers each command; a loaded machine may stall it
            "--stabilizer",
            *options,
        ],
        cwd=REPOSITORY,
        capture_output=True,
        text=True,
        timeout=10 * START_TIMEOUT_S,
    )


def test_gaitlab_play_over_udp_walks_stabilized_as_planned(exported_tables: Path, tulip: Robot) -> None:
    table = exported_tables / f"{STABILIZED_WALK}.table.npz"
    with running_server("--watchdog-ms", "2000") as server:
        played = _play_over_udp(table, server)
        output = _finished(server)
    print(played.stdout, output)
    assert played.returncode == 0, played.stdout + played.stderr
    assert "falls              none" in played.stdout and "stabilizer" not in played.stdout
    dx, dy, _ = planned_displacement(load_sequence([table], tulip, tulip.control_period_s))
    planned = math.hypot(dx, dy)
    assert abs(np.linalg.norm(_server_moved(output)) - planned) <= 0.02 * planned
    assert " 0 corrupt" in output


FAULT_AT_S = 1.5
"""Robot time at which the sim server breaks a sensor field (mid standing ramp: the robot is loaded)."""


@pytest.mark.parametrize(
    ("fault", "warning"),
    [
        ("force:missing", "left foot force sensor 0 reads nan N"),
        ("imu:missing", "IMU gyro reads nan rad/s"),
        ("force:frozen", "foot force sensors unchanged under load for 50 periods"),
        ("imu:frozen", "IMU reading unchanged for 50 periods"),
    ],
)
def test_a_sensor_missing_or_stuck_over_udp_turns_the_stabilizer_off(
    fault: str, warning: str, exported_tables: Path
) -> None:
    """The robot sends NaN for a reading it lacks, or keeps sending an old one: `gaitlab play` falls
    back to open loop with the latched warning, and every command it sends stays finite (the robot
    side refuses a COMMAND with a non-finite torque as corrupt; the player could not even encode one)."""
    table = exported_tables / f"{STABILIZED_WALK}.table.npz"
    with running_server("--watchdog-ms", "2000", "--sensor-fault", f"{fault}@{FAULT_AT_S}") as server:
        played = _play_over_udp(table, server, "--duration", str(FAULT_AT_S + 1.0))
        output = _finished(server)
    print(played.stdout, output)
    assert played.returncode == 0, played.stdout + played.stderr
    lines = [line for line in played.stdout.splitlines() if line.lstrip().startswith("stabilizer")]
    assert len(lines) == 1, played.stdout
    assert warning in lines[0] and "stabilizer off (open loop)" in lines[0]
    detected_at = float(re.search(r"t = ([\d.]+) s", lines[0]).group(1))  # type: ignore[union-attr]
    assert FAULT_AT_S <= detected_at <= FAULT_AT_S + 0.06
    assert " 0 corrupt" in output and "falls              none" in played.stdout
