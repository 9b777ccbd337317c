"""The robot side of the hardware link with MuJoCo behind it: `python -m runtime.sim.sim_server
--robot tulip --port N` serves one controller over UDP (docs/hardware-protocol.md).

Clock. The simulation runs in lockstep with the controller: each fresh COMMAND is applied for one
period (`MujocoSim.step`) and answered at once with a STATE, so a controller that reads a STATE,
computes and sends gets exactly the exchange of an in-process `MujocoSim`. The simulation waits
for a late controller (up to the watchdog), which real hardware cannot do.

Watchdog. The robot clock starts with the first COMMAND after a RESET. If no COMMAND arrives for
`watchdog_s` (20 ms; counted on this process's monotonic clock from the receipt of the last
COMMAND), the robot behaves as the hardware would have in that time: the motor drivers hold the
last command (STATEs flagged HELD) until the watchdog expires, then every joint is damped
(mode DAMPING, flag WATCHDOG), latched until the next RESET. With a 1 ms period and 20 ms that is
19 HELD steps, then DAMPING from the 20th step: the first damped STATE is 20 periods after the reply
to the last command (robot time `time_s`, STATE sequence numbers), 21 ms after that command took
effect. While latched the robot runs in real time by itself (one damped step and STATE per period;
COMMANDs are counted and ignored) until a RESET or BYE.

Authentication. With a link key (`--key-file`, `runtime.link.auth`) the server speaks only the
authenticated protocol (version 2): a packet whose tag does not verify, an unauthenticated one, or
a verified one of another session (a replay of a recorded session) is refused and counted; within
the session, a packet whose sequence is not newer (a replay, a reordering) is refused as stale. A
verified HELLO opens a new session for its sender, which becomes the controller only with its first
packet in that session, so that a replayed HELLO cannot take the robot from its controller.
`--allow-remote` needs a key. The key itself is never printed.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import selectors
import signal
import socket
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import TextIO

import numpy as np

from runtime.backend import CommandMode, JointCommand, RobotState
from runtime.errors import GaitlabRuntimeError
from runtime.link import protocol
from runtime.link.auth import LinkKey, Seal, load_key, new_session
from runtime.link.protocol import StateFlags
from runtime.realtime import enter_realtime, garbage_collection_paused
from runtime.robot.model import Robot
from runtime.robot.side import Side
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.sensor_faults import SensorFault

WATCHDOG_S = 0.020
"""Without a COMMAND for this long the robot latches damping [s]."""
MAX_CATCH_UP_STEPS = 100
"""While latched, a server that fell further behind real time than this many periods skips the
excess steps instead of sending a burst of STATEs."""
MAX_LOGGED = 5
"""Each kind of refused packet is reported on stderr at most this many times."""


@dataclass
class ServerStats:
    """What the robot side counted (packets and steps)."""

    commands: int = 0
    """COMMANDs applied (one step each)."""
    ignored_commands: int = 0
    """COMMANDs not applied: before a RESET, or while damping is latched."""
    stale: int = 0
    """Packets from the controller whose sequence was not newer than the last one (dropped)."""
    corrupt: int = 0
    """Datagrams refused by `protocol.decode` (framing, CRC, fields)."""
    unauthenticated: int = 0
    """Datagrams refused by authentication (tag, version 1 with a key, another session)."""
    foreign: int = 0
    """Packets from an address other than the handshaken controller (ignored)."""
    held_steps: int = 0
    """Steps run with the last command held (watchdog running)."""
    damping_steps: int = 0
    """Steps run with damping latched by the watchdog."""
    skipped_steps: int = 0
    """Real-time steps skipped while latched because the server fell behind."""
    states_sent: int = 0
    states_dropped: int = 0
    """STATEs not sent because of `drop_after` (a test hook)."""
    send_errors: int = 0


class SimServer:
    """Serves one controller over UDP with a `MujocoSim` behind it (see the module docstring).

    `port` 0 picks a free port (read it from `address`). `host` must be loopback unless
    `allow_remote`, which needs a `key` (then only authenticated packets are accepted). `drop_after`
    (a test hook) stops sending STATEs after that many, while still simulating, so that the
    controller sees a stale stream. `sensor_fault` (a test hook, `runtime.sim.sensor_faults`) breaks a
    sensor field of the STATEs sent from a robot time on.
    """

    def __init__(
        self,
        robot: Robot,
        port: int = protocol.DEFAULT_PORT,
        host: str = "127.0.0.1",
        *,
        allow_remote: bool = False,
        watchdog_s: float = WATCHDOG_S,
        drop_after: int | None = None,
        log: TextIO | None = None,
        key: LinkKey | None = None,
        sensor_fault: SensorFault | None = None,
    ):
        if allow_remote and key is None:
            raise protocol.RemoteAddressError(
                "--allow-remote needs a link key (--key-file): without authentication anyone who can "
                "reach the port could command the robot"
            )
        if not 0 < watchdog_s < math.inf:
            raise GaitlabRuntimeError(f"watchdog must be positive, found {watchdog_s} s")
        if drop_after is not None and drop_after < 0:
            raise GaitlabRuntimeError(f"drop_after must be a count >= 0, found {drop_after}")
        self.robot = robot
        self.sim = MujocoSim(robot)
        self.period_s = self.sim.period_s
        self.watchdog_s = float(watchdog_s)
        self.drop_after = drop_after
        self.sensor_fault = sensor_fault
        self.stats = ServerStats()
        self._log = sys.stderr if log is None else log
        self._logged: dict[str, int] = {}
        self._period_ns = round(self.period_s * 1e9)
        self.start_midpoint_m = self.soles_midpoint_m()
        self._watchdog_ns = round(self.watchdog_s * 1e9)
        self._damping_tick = max(1, math.ceil(self._watchdog_ns / self._period_ns))
        self._limits_Nm = robot.limits.torque_Nm

        bind_host = protocol.resolve_ipv4(host, allow_remote)
        self._socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self._socket.bind((bind_host, port))
        except OSError as error:
            self._socket.close()
            raise protocol.LinkError(f"cannot listen on {bind_host}:{port}: {error}") from None
        self._socket.setblocking(False)
        self.address: tuple[str, int] = self._socket.getsockname()
        self._wake_r, self._wake_w = socket.socketpair()
        self._wake_r.setblocking(False)
        self._wake_w.setblocking(False)
        self._selector = selectors.DefaultSelector()
        self._selector.register(self._socket, selectors.EVENT_READ)
        self._selector.register(self._wake_r, selectors.EVENT_READ)
        self._stopping = False

        self._key = key
        self._session = b""
        """The controller's session (version 2), b"" for version 1."""
        self._pending: tuple[tuple[str, int], bytes, int] | None = None
        """A session opened by a verified HELLO: (sender, session, HELLO sequence), until its first packet."""
        self._tx_sequence = 0
        self._peer: tuple[str, int] | None = None
        self._last_rx_sequence = -1
        self._ready = False
        """A RESET has put the simulation in a known state."""
        self._armed = False
        """A COMMAND was applied since the last RESET: the robot clock and the watchdog run."""
        self._latched = False
        self._anchor_ns = 0
        """Receipt of the last applied COMMAND [ns, monotonic]."""
        self._tick = 0
        """Steps the robot ran by itself since the last applied COMMAND."""
        self._held = JointCommand(0, CommandMode.DAMPING, np.zeros(robot.nq))
        self._held_saturated = False
        self._held_reply_to = 0

    # ------------------------------------------------------------------ lifecycle

    def soles_midpoint_m(self) -> np.ndarray:
        """Ground truth: the middle between the two sole frames in the world [m]."""
        return 0.5 * (self.sim.sole_position_m(Side.LEFT) + self.sim.sole_position_m(Side.RIGHT))

    def serve(self) -> None:
        """Serve until a BYE from the controller or `stop()`."""
        while not self._stopping:
            if self._receive_all():  # commands first: one that came in time is never late
                return
            due = self._run_clock(time.monotonic_ns())
            timeout = None if due is None else max(0.0, (due - time.monotonic_ns()) / 1e9)
            for key, _ in self._selector.select(timeout):
                if key.fileobj is self._wake_r:
                    self._drain_wake()

    def stop(self) -> None:
        """Make `serve` return soon; safe to call from a signal handler."""
        self._stopping = True
        with contextlib.suppress(OSError):
            self._wake_w.send(b"x")

    def close(self) -> None:
        """Release the sockets."""
        self._selector.close()
        for sock in (self._socket, self._wake_r, self._wake_w):
            sock.close()

    def __enter__(self) -> SimServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ receiving

    def _drain_wake(self) -> None:
        with contextlib.suppress(OSError):
            while self._wake_r.recv(64):
                pass

    def _receive_all(self) -> bool:
        """Handle every queued datagram in order; True when a BYE ended the session."""
        while True:
            try:
                data, sender = self._socket.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                return False
            except ConnectionError:
                continue
            if self._handle(data, sender, time.monotonic_ns()):
                return True

    def _report(self, kind: str, message: str) -> None:
        count = self._logged.get(kind, 0)
        if count < MAX_LOGGED:
            self._logged[kind] = count + 1
            more = " (further ones not reported)" if count + 1 == MAX_LOGGED else ""
            print(f"sim-server: {message}{more}", file=self._log, flush=True)

    def _handle(self, data: bytes, sender: tuple[str, int], now_ns: int) -> bool:
        try:
            message = protocol.decode(data, nq=self.robot.nq, key=self._key)
        except protocol.BadAuthenticationError as error:
            self.stats.unauthenticated += 1
            self._report("unauthenticated", f"refused a packet from {sender[0]}:{sender[1]}: {error}")
            return False
        except protocol.FramingError as error:
            self.stats.corrupt += 1
            self._report("corrupt", f"refused a packet from {sender[0]}:{sender[1]}: {error}")
            return False
        if isinstance(message, protocol.Hello):
            self._hello(message, sender, protocol.session_of(data))
            return False
        if self._key is not None and not self._in_session(sender, protocol.session_of(data)):
            self.stats.unauthenticated += 1
            self._report(
                "session", f"refused a packet from {sender[0]}:{sender[1]}: not of its session (a replay?)"
            )
            return False
        if sender != self._peer:
            self.stats.foreign += 1
            self._report("foreign", f"ignored a packet from {sender[0]}:{sender[1]}: no accepted HELLO")
            return False
        if message.sequence <= self._last_rx_sequence:
            self.stats.stale += 1
            return False
        self._last_rx_sequence = message.sequence
        if isinstance(message, protocol.Bye):
            return True
        if isinstance(message, protocol.Reset):
            self._reset(message)
        elif isinstance(message, protocol.Command):
            self._command(message, now_ns)
        else:
            self._report("unexpected", f"ignored a {type(message).__name__} from the controller")
        return False

    def _in_session(self, sender: tuple[str, int], session: bytes) -> bool:
        """Whether a verified packet belongs to the controller's session, or opens the pending one
        (then its sender becomes the controller)."""
        if (sender, session) == (self._peer, self._session):
            return True
        if self._pending is None or self._pending[:2] != (sender, session):
            return False
        self._accept(sender, session, self._pending[2])
        self._pending = None
        return True

    def _accept(self, sender: tuple[str, int], session: bytes, hello_sequence: int) -> None:
        self._peer, self._session = sender, session
        self._last_rx_sequence = hello_sequence
        self._ready = self._armed = self._latched = False

    def _hello(self, hello: protocol.Hello, sender: tuple[str, int], nonce: bytes) -> None:
        accepted = hello.nq == self.robot.nq and hello.model_sha256 == self.robot.model_hash
        seal = None
        if accepted and self._key is not None:
            session = new_session()
            self._pending = (sender, session, hello.sequence)
            seal = Seal(self._key, session, binding=nonce)
        elif accepted:
            self._accept(sender, b"", hello.sequence)
        else:
            self._report(
                "hello",
                f"refused controller {sender[0]}:{sender[1]}: it has model {hello.model_sha256} "
                f"(nq {hello.nq}), this robot is {self.robot.name} model {self.robot.model_hash} "
                f"(nq {self.robot.nq})",
            )
        packet = protocol.encode_welcome(
            self._next_sequence(),
            self.robot.nq,
            self.robot.model_hash,
            accepted,
            self._period_ns,
            self._watchdog_ns,
            seal=seal if seal is not None else self._seal_for_refusal(nonce),
        )
        self._send(packet, sender)

    def _seal_for_refusal(self, nonce: bytes) -> Seal | None:
        """A refusing WELCOME is sealed too (with a session nobody holds) where a key is set."""
        return None if self._key is None else Seal(self._key, new_session(), binding=nonce)

    def _reset(self, reset: protocol.Reset) -> None:
        state = self.sim.reset(reset.q_rad)
        self.start_midpoint_m = self.soles_midpoint_m()
        self._ready = True
        self._armed = self._latched = False
        self._tick = 0
        if self.sensor_fault is not None:
            self.sensor_fault.reset()
        self._send_state(state, CommandMode.TORQUE, StateFlags.RESET_REPLY, reset.sequence)

    def _command(self, message: protocol.Command, now_ns: int) -> None:
        if not self._ready or self._latched:
            self.stats.ignored_commands += 1
            if not self._ready:
                self._report("not-ready", "ignored a COMMAND before the first RESET")
            return
        command = message.command
        flags = StateFlags.NONE
        if command.mode is CommandMode.TORQUE:
            torque = np.clip(command.torque_Nm, -self._limits_Nm, self._limits_Nm)
            if np.any(torque != command.torque_Nm):
                flags |= StateFlags.SATURATED
            command = JointCommand(command.sequence, command.mode, torque)
        state = self.sim.step(command)
        self.stats.commands += 1
        self._held, self._held_saturated, self._held_reply_to = command, bool(flags), message.sequence
        self._armed, self._anchor_ns, self._tick = True, now_ns, 0
        self._send_state(state, command.mode, flags, message.sequence)

    # ------------------------------------------------------------------ the robot's own clock

    def _run_clock(self, now_ns: int) -> int | None:
        """Run the steps the robot owes by itself up to `now_ns`; the time of the next one [ns]."""
        while self._armed:
            tick = self._tick + 1
            due = self._anchor_ns + max(tick * self._period_ns, self._watchdog_ns)
            if due > now_ns:
                return due
            behind = (now_ns - due) // self._period_ns
            if tick > self._damping_tick and behind > MAX_CATCH_UP_STEPS:
                skip = behind - MAX_CATCH_UP_STEPS
                self._tick += skip
                self.stats.skipped_steps += skip
                continue
            self._own_step(tick)
        return None

    def _own_step(self, tick: int) -> None:
        """Step `tick` (1, 2, ...) since the last COMMAND: the held command, then damping."""
        self._tick = tick
        if tick >= self._damping_tick:
            self._latched = True
            command = JointCommand(self._held.sequence, CommandMode.DAMPING, self._held.torque_Nm)
            flags = StateFlags.WATCHDOG
            self.stats.damping_steps += 1
        else:
            command = self._held
            flags = StateFlags.HELD | (StateFlags.SATURATED if self._held_saturated else StateFlags.NONE)
            self.stats.held_steps += 1
        state = self.sim.step(command)
        self._send_state(state, command.mode, flags, self._held_reply_to)

    # ------------------------------------------------------------------ sending

    def _seal(self) -> Seal | None:
        """What the packets to the controller are sealed with (None: version 1)."""
        return None if self._key is None else Seal(self._key, self._session)

    def _next_sequence(self) -> int:
        sequence = self._tx_sequence
        self._tx_sequence += 1
        return sequence

    def _send_state(self, state: RobotState, mode: CommandMode, flags: StateFlags, reply_to: int) -> None:
        """Send `state` (as `sensor_fault` breaks it) to the controller, unless `drop_after` says not to."""
        if self.sensor_fault is not None:
            state = self.sensor_fault.seen(state)
        packet = protocol.encode_state(self._next_sequence(), state, mode, flags, reply_to, seal=self._seal())
        if self.drop_after is not None and self.stats.states_sent >= self.drop_after:
            self.stats.states_dropped += 1
            return
        if self._peer is not None and self._send(packet, self._peer):
            self.stats.states_sent += 1

    def _send(self, packet: bytes, address: tuple[str, int]) -> bool:
        try:
            self._socket.sendto(packet, address)
        except OSError as error:
            self.stats.send_errors += 1
            self._report("send", f"cannot send to {address[0]}:{address[1]}: {error}")
            return False
        return True


def build_parser(prog: str = "python -m runtime.sim.sim_server") -> argparse.ArgumentParser:
    """Arguments of the sim server."""
    parser = argparse.ArgumentParser(
        prog=prog,
        description="Robot side of the hardware link with MuJoCo behind it (docs/hardware-protocol.md).",
    )
    add_arguments(parser)
    return parser


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the sim server's options to `parser`."""
    parser.add_argument(
        "--robot", default="tulip", help="robot name (folder under robots/) or a robot folder"
    )
    parser.add_argument(
        "--port", type=int, default=protocol.DEFAULT_PORT, help="UDP port; 0 picks a free one (printed)"
    )
    parser.add_argument(
        "--host", default="127.0.0.1", help="address to bind (loopback unless --allow-remote)"
    )
    parser.add_argument(
        "--allow-remote", action="store_true", help="allow binding a non-loopback address (needs --key-file)"
    )
    parser.add_argument(
        "--key-file",
        type=Path,
        help="link key (hex, mode 0600): speak only the authenticated protocol (version 2)",
    )
    parser.add_argument(
        "--watchdog-ms",
        type=float,
        default=WATCHDOG_S * 1000,
        help="latch damping after this long without a COMMAND [ms]",
    )
    parser.add_argument(
        "--realtime",
        action="store_true",
        help="run as a robot's computer would: SCHED_FIFO where allowed, memory locked, the GC paused",
    )
    parser.add_argument(
        "--cpu", type=int, action="append", help="with --realtime: run on this CPU (repeatable)"
    )
    parser.add_argument(
        "--drop-after",
        type=int,
        metavar="N",
        help="test hook: stop sending STATEs after N of them (the simulation goes on)",
    )
    parser.add_argument(
        "--sensor-fault",
        metavar="SENSOR:KIND@T",
        help="test hook: from robot time T [s] on, send the force sensors or the IMU (SENSOR force|imu) "
        "as NaN (KIND missing) or stuck at their value at T (frozen)",
    )


def run(args: argparse.Namespace) -> int:
    """Serve with parsed arguments until BYE, SIGTERM or SIGINT. Exit code 0, or 2 on bad input."""
    from runtime.robot.model import load_robot

    try:
        robot = load_robot(args.robot)
        key = load_key(args.key_file) if args.key_file is not None else None
        server = SimServer(
            robot,
            args.port,
            args.host,
            allow_remote=args.allow_remote,
            watchdog_s=args.watchdog_ms / 1000,
            drop_after=args.drop_after,
            key=key,
            sensor_fault=None if args.sensor_fault is None else SensorFault.parse(args.sensor_fault),
        )
    except GaitlabRuntimeError as error:
        print(f"sim-server: error: {error}", file=sys.stderr)
        return 2

    def on_signal(signum: int, frame: FrameType | None) -> None:
        server.stop()

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGTERM, signal.SIGINT)}
    try:
        host, port = server.address
        setup = enter_realtime(cpus=args.cpu) if args.realtime else None
        print(
            f"sim-server: robot {robot.name} (model {robot.model_hash[:12]}, nq {robot.nq}) "
            f"listening on {host}:{port}" + (" (authenticated, protocol version 2)" if key else ""),
            flush=True,
        )
        if setup is not None:
            print(f"sim-server: {setup.describe()}, GC paused", flush=True)
        with garbage_collection_paused() if setup is not None else contextlib.nullcontext():
            server.serve()
        s = server.stats
        print(
            f"sim-server: done: {s.commands} commands, {s.held_steps} held and {s.damping_steps} "
            f"damped steps, {s.ignored_commands} ignored, {s.stale} stale, {s.corrupt} corrupt, "
            f"{s.unauthenticated} unauthenticated, {s.states_sent} states sent",
            flush=True,
        )
        moved = server.soles_midpoint_m() - server.start_midpoint_m
        print(
            f"sim-server: ground truth: the soles' midpoint moved dx {moved[0]:+.4f} m, dy {moved[1]:+.4f} m since the last reset",
            flush=True,
        )
    finally:
        server.close()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0


def main(argv: Sequence[str] | None = None, prog: str = "python -m runtime.sim.sim_server") -> int:
    """Entry point of `python -m runtime.sim.sim_server` (and `gaitlab sim-server`, as `prog`):
    exit code 0, or 2 for bad arguments, robot or address."""
    parser = build_parser(prog)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:
        return int(exit_.code or 0)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
