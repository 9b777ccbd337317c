"""A sim server in its own process for the link tests, and what they drive it with."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from controllers.pd import pd_torque
from runtime.backend import CommandMode, JointCommand, RobotState
from runtime.link.auth import LinkKey
from runtime.link.udp_backend import UdpBackend
from runtime.robot.model import Robot
from tests.paths import REPOSITORY

START_TIMEOUT_S = 60.0
"""Process start (imports, robot model, MuJoCo scene) on a loaded machine."""
REPLY_TIMEOUT_S = 2.0
"""How long the tests' backends wait for a STATE when they expect one."""


def pd(robot: Robot, state: RobotState, sequence: int) -> JointCommand:
    torque = pd_torque(
        robot.q_standing_rad,
        np.zeros(robot.nq),
        state.q_rad,
        state.qd_rad_s,
        robot.kp_Nm_per_rad,
        robot.kd_Nms_per_rad,
    )
    return JointCommand(sequence, CommandMode.TORQUE, torque)


@dataclasses.dataclass
class Server:
    process: subprocess.Popen[str]
    port: int
    log: Path

    @property
    def address(self) -> tuple[str, int]:
        return ("127.0.0.1", self.port)

    def stderr(self) -> str:
        return self.log.read_text() if self.log.exists() else ""


@contextlib.contextmanager
def running_server(*options: str) -> Iterator[Server]:
    """`python -m runtime.sim.sim_server --port 0 ...` in its own process; ended with SIGTERM
    unless a BYE ended it, and it must exit with code 0 either way."""
    with tempfile.TemporaryDirectory() as folder:
        log = Path(folder) / "stderr.txt"
        with log.open("w") as stderr:
            process = subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "runtime.sim.sim_server",
                    "--robot",
                    "tulip",
                    "--port",
                    "0",
                    *options,
                ],
                cwd=REPOSITORY,
                stdout=subprocess.PIPE,
                stderr=stderr,
                text=True,
            )
        try:
            lines: list[str] = []
            reader = threading.Thread(target=lambda: lines.append(process.stdout.readline()), daemon=True)  # type: ignore[union-attr]
            reader.start()
            reader.join(START_TIMEOUT_S)
            found = re.search(r"listening on [\d.]+:(\d+)", lines[0]) if lines else None
            if found is None:
                raise RuntimeError(f"sim server did not report its port: {lines!r}\n{log.read_text()}")
            yield Server(process, int(found.group(1)), log)
        finally:
            terminated = process.poll() is None
            if terminated:
                process.send_signal(signal.SIGTERM)
                try:
                    process.wait(START_TIMEOUT_S)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()
            if process.stdout is not None:
                process.stdout.close()
        # every server started here must have exited cleanly (on SIGTERM, or on a test's BYE)
        if process.returncode != 0:
            raise AssertionError(
                f"sim server exited with {process.returncode}"
                f"{' on SIGTERM' if terminated else ''}:\n{log.read_text()}"
            )


def patient_backend(robot: Robot, address: tuple[str, int], key: LinkKey | None = None) -> UdpBackend:
    """A backend with generous waits for a loaded machine (authenticated with `key`)."""
    return UdpBackend(
        robot,
        address,
        timeout_s=REPLY_TIMEOUT_S,
        handshake_timeout_s=START_TIMEOUT_S,
        reset_timeout_s=10.0,
        key=key,
    )


@contextlib.contextmanager
def stress_load(seconds: float) -> Iterator[subprocess.Popen[bytes]]:
    """`stress-ng --cpu 0` (one busy worker per CPU, normal priority) for at most `seconds`; it
    stops by itself, and is ended when the block ends. stress-ng comes with `make setup`."""
    stress_ng = shutil.which("stress-ng")
    if stress_ng is None:
        raise AssertionError(
            "stress-ng is missing: `make setup` installs it from Debian's packages (needs root)"
        )
    process = subprocess.Popen([stress_ng, "--cpu", "0", "--timeout", f"{seconds:.0f}s", "--quiet"])
    try:
        yield process
    finally:
        if process.poll() is None:
            process.terminate()
        process.wait(START_TIMEOUT_S)


def paced_run(seconds: float, realtime: bool, json_out: Path) -> dict[str, Any]:
    """The paced control loop (`runtime.link.paced`) against a sim server, each in its own process
    (with `realtime`: both real-time, the server on CPU 0 and the loop on CPU 1 where there are
    two); its figures."""
    two = len(os.sched_getaffinity(0)) > 1
    server_options = ("--realtime", *(("--cpu", "0") if two else ())) if realtime else ()
    loop_options = ("--realtime", *(("--cpu", "1") if two else ())) if realtime else ()
    with running_server(*server_options) as server:
        done = subprocess.run(
            [
                sys.executable,
                "-m",
                "runtime.link.paced",
                "--port",
                str(server.port),
                "--seconds",
                str(seconds),
                "--json",
                str(json_out),
                *loop_options,
            ],
            cwd=REPOSITORY,
            capture_output=True,
            text=True,
            timeout=START_TIMEOUT_S + 10 * seconds,
        )
        if done.returncode != 0:
            raise AssertionError(f"paced loop failed ({done.returncode}):\n{done.stdout}\n{done.stderr}")
        server.process.wait(START_TIMEOUT_S)  # the loop's BYE ends the server
    figures: dict[str, Any] = json.loads(json_out.read_text())
    figures["printed"] = done.stdout
    return figures
