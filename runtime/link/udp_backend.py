"""The controller side of the hardware link: a `Backend` that talks to a robot (or
`runtime.sim.sim_server`) over UDP (docs/hardware-protocol.md).

Construction does the HELLO/WELCOME handshake and refuses a robot that runs another model (hash)
or joint count. With a `key` (`runtime.link.auth`) it speaks the authenticated protocol (version 2):
every packet sealed with an HMAC-SHA256 tag, a STATE that does not verify or belongs to another
session refused; a non-loopback robot (`allow_remote`) needs one. `reset` sends RESET and waits for its STATE; `step` sends one COMMAND and waits up
to `timeout_s` (one period by default) for a STATE newer than the last one, returning None when
none came in time. Duplicate, out-of-order and corrupt datagrams are dropped and counted in
`stats`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import socket
import time
from dataclasses import dataclass

import numpy as np

from runtime.backend import Backend, JointCommand, RobotState
from runtime.link import protocol
from runtime.link.auth import LinkKey, Seal, new_session
from runtime.link.protocol import StateFlags
from runtime.robot.model import Robot

HANDSHAKE_TIMEOUT_S = 5.0
"""How long construction waits for a WELCOME, resending HELLO [s]."""
RESET_TIMEOUT_S = 2.0
"""How long `reset` waits for the robot's STATE, resending RESET [s]."""
RESEND_INTERVAL_S = 0.25
"""Interval between repeated HELLOs or RESETs while no answer came [s]."""

_UNSOLICITED = StateFlags.HELD | StateFlags.WATCHDOG | StateFlags.RESET_REPLY


@dataclass
class LinkStats:
    """Counters of the controller side, for reporting."""

    sent: int = 0
    """Packets sent."""
    received: int = 0
    """Fresh STATEs accepted."""
    timeouts: int = 0
    """`step` or `poll` calls that returned None (no fresh STATE in time)."""
    late: int = 0
    """Fresh replies to an older COMMAND than the last one sent (their step had given up)."""
    lost: int = 0
    """Robot packets missing from its sequence numbers (gaps)."""
    stale: int = 0
    """STATEs dropped: not newer than the last accepted one (duplicate, out of order), or from
    before a RESET."""
    corrupt: int = 0
    """Datagrams refused by `protocol.decode` (CRC, magic, version, length, type, field)."""
    unauthenticated: int = 0
    """Datagrams refused by authentication: a tag that does not verify under the key, a version-1
    packet where a key is configured, or a verified packet of another session (a replay)."""
    superseded: int = 0
    """Fresh STATEs skipped by `step` because a newer one was already queued."""
    unexpected: int = 0
    """Well-formed packets that were not STATEs (a repeated WELCOME, say)."""


class UdpBackend:
    """A robot at `address` (host, port) over UDP; loopback unless `allow_remote=True`, which
    needs a `key` (authenticated protocol; with a key, loopback is authenticated too).

    `timeout_s` is how long `step` waits for a fresh STATE (default: the robot's period). The
    robot's period and watchdog come from its WELCOME.
    """

    def __init__(
        self,
        robot: Robot,
        address: tuple[str, int] = ("127.0.0.1", protocol.DEFAULT_PORT),
        *,
        timeout_s: float | None = None,
        handshake_timeout_s: float = HANDSHAKE_TIMEOUT_S,
        reset_timeout_s: float = RESET_TIMEOUT_S,
        allow_remote: bool = False,
        key: LinkKey | None = None,
    ):
        if allow_remote and key is None:
            raise protocol.RemoteAddressError(
                "allow_remote needs a link key (--key-file): without authentication anyone who can "
                "reach the robot's port could command it"
            )
        host = protocol.resolve_ipv4(address[0], allow_remote)
        self._key = key
        self._seal: Seal | None = None
        """Key and session of every packet after the handshake (None: version 1)."""
        self._session = b""
        """Session field of the last packet `_receive` returned."""
        self.robot = robot
        self.address = (host, int(address[1]))
        self.reset_timeout_s = reset_timeout_s
        self.stats = LinkStats()
        self.last_message: protocol.State | None = None
        """The last STATE returned, with the robot's mode, flags and timestamps."""
        self.last_round_trip_s: float | None = None
        """Time from sending the last COMMAND to `step` returning its STATE [s]."""
        self._tx_sequence = 0
        self._rx_sequence = -1
        self._last_command_sequence = -1
        self._closed = False
        self._socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            local = "127.0.0.1" if self.address[0].startswith("127.") else "0.0.0.0"
            self._socket.bind((local, 0))
            self._socket.connect(self.address)
            welcome = self._handshake(handshake_timeout_s)
        except BaseException:
            self._socket.close()
            self._closed = True
            raise
        self.period_s = welcome.period_ns / 1e9
        self.watchdog_s = welcome.watchdog_ns / 1e9
        self.timeout_s = self.period_s if timeout_s is None else float(timeout_s)

    # ------------------------------------------------------------------ Backend

    def reset(self, q_rad: np.ndarray) -> RobotState:
        """Send RESET (repeated while unanswered) and return the robot's STATE at `q_rad`."""
        deadline = time.monotonic() + self.reset_timeout_s
        pending: set[int] = set()
        while time.monotonic() < deadline:
            sequence = self._send(protocol.encode_reset(self._next_sequence(), q_rad, seal=self._seal))
            pending.add(sequence)
            resend = min(deadline, time.monotonic() + RESEND_INTERVAL_S)
            while (message := self._receive(resend)) is not None:
                if (
                    isinstance(message, protocol.State)
                    and message.flags & StateFlags.RESET_REPLY
                    and message.reply_to in pending
                ):
                    self._rx_sequence = message.sequence
                    self._last_command_sequence = -1
                    self.stats.received += 1
                    self.last_message = message
                    return message.state
                self._count_other(message)
        raise protocol.LinkTimeoutError(
            f"robot at {self._where()} did not answer RESET within {self.reset_timeout_s:g} s"
        )

    def step(self, command: JointCommand) -> RobotState | None:
        """Send `command` and return the newest fresh STATE that arrives within `timeout_s`."""
        started = time.monotonic()
        based_on = max(self._rx_sequence, 0)
        self._last_command_sequence = self._send(
            protocol.encode_command(self._next_sequence(), command, based_on, seal=self._seal)
        )
        newest = self._fresh_state(started + self.timeout_s)
        if newest is None:
            self.stats.timeouts += 1
            return None
        while (newer := self._fresh_state(None)) is not None:
            self.stats.superseded += 1
            newest = newer
        self.last_message = newest
        self.last_round_trip_s = time.monotonic() - started
        return newest.state

    def poll(self, timeout_s: float | None = None) -> RobotState | None:
        """The next fresh STATE in arrival order, without sending (e.g. to watch a damped robot);
        None after `timeout_s` (default `timeout_s` of the backend)."""
        wait = self.timeout_s if timeout_s is None else timeout_s
        message = self._fresh_state(time.monotonic() + wait)
        if message is None:
            self.stats.timeouts += 1
            return None
        self.last_message = message
        return message.state

    def close(self, bye: bool = True) -> None:
        """Say BYE (best effort; the sim server exits on it) unless `bye` is False, and release
        the socket."""
        if self._closed:
            return
        self._closed = True
        if bye:
            with contextlib.suppress(OSError):
                self._send(protocol.encode_bye(self._next_sequence(), seal=self._seal))
        self._socket.close()

    def __enter__(self) -> UdpBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ internals

    def _where(self) -> str:
        return f"{self.address[0]}:{self.address[1]}"

    def _next_sequence(self) -> int:
        sequence = self._tx_sequence
        self._tx_sequence += 1
        return sequence

    def _send(self, packet: bytes) -> int:
        """Send a packet; returns its sequence number."""
        # ConnectionRefusedError: an ICMP "port unreachable" for an earlier datagram; UDP carries on
        with contextlib.suppress(ConnectionRefusedError):
            self._socket.send(packet)
        self.stats.sent += 1
        return int.from_bytes(packet[8:16], "little")

    def _handshake(self, timeout_s: float) -> protocol.Welcome:
        deadline = time.monotonic() + timeout_s
        nonce = new_session() if self._key is not None else b""
        hello_seal = Seal(self._key, nonce) if self._key is not None else None
        while time.monotonic() < deadline:
            hello = protocol.encode_hello(
                self._next_sequence(), self.robot.nq, self.robot.model_hash, seal=hello_seal
            )
            self._send(hello)
            resend = min(deadline, time.monotonic() + RESEND_INTERVAL_S)
            while (message := self._receive(resend, binding=nonce)) is not None:
                if isinstance(message, protocol.Welcome):
                    self._check_welcome(message)
                    self._rx_sequence = message.sequence
                    if self._key is not None:
                        self._seal = Seal(self._key, self._session)
                    return message
                self._count_other(message)
        raise protocol.LinkTimeoutError(f"no robot answered HELLO at {self._where()} within {timeout_s:g} s")

    def _check_welcome(self, welcome: protocol.Welcome) -> None:
        ours, theirs = self.robot.model_hash, welcome.model_sha256
        if theirs != ours or welcome.nq != self.robot.nq:
            raise protocol.ModelMismatchError(
                f"robot at {self._where()} runs model {theirs} with {welcome.nq} joints; this "
                f"controller has {self.robot.name} model {ours} with {self.robot.nq} joints: refusing it"
            )
        if not welcome.accepted:
            raise protocol.HandshakeError(f"robot at {self._where()} refused this controller")

    def _receive(self, deadline: float | None, binding: bytes = b"") -> protocol.Message | None:
        """The next well-formed (and, with a key, verified) packet before `deadline` (monotonic
        [s]; None: only what is queued now), counting and skipping the others. After the handshake
        a verified packet of another session is a replay: refused. Its session: `_session`."""
        while True:
            if deadline is None:
                self._socket.settimeout(0.0)
            else:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None
                self._socket.settimeout(remaining)
            try:
                data = self._socket.recv(65536)
            except (TimeoutError, BlockingIOError):
                return None
            except ConnectionRefusedError:
                continue
            try:
                message = protocol.decode(data, nq=self.robot.nq, key=self._key, binding=binding)
            except protocol.BadAuthenticationError:
                self.stats.unauthenticated += 1
                continue
            except protocol.FramingError:
                self.stats.corrupt += 1
                continue
            self._session = protocol.session_of(data)
            if self._seal is not None and self._session != self._seal.session:
                self.stats.unauthenticated += 1
                continue
            return message

    def _fresh_state(self, deadline: float | None) -> protocol.State | None:
        """The next STATE newer than the last accepted one, before `deadline`."""
        while (message := self._receive(deadline)) is not None:
            if not isinstance(message, protocol.State):
                self._count_other(message)
                continue
            if message.sequence <= self._rx_sequence:
                self.stats.stale += 1
                continue
            if message.flags & StateFlags.RESET_REPLY:  # a repeated RESET answered twice
                self._rx_sequence = message.sequence
                self.stats.stale += 1
                continue
            self.stats.lost += message.sequence - self._rx_sequence - 1
            self._rx_sequence = message.sequence
            self.stats.received += 1
            if not message.flags & _UNSOLICITED and message.reply_to < self._last_command_sequence:
                self.stats.late += 1
            return message
        return None

    def _count_other(self, message: protocol.Message) -> None:
        if isinstance(message, protocol.State):
            self.stats.stale += 1
        else:
            self.stats.unexpected += 1

    def stats_snapshot(self) -> LinkStats:
        """A copy of the counters."""
        return dataclasses.replace(self.stats)


def _is_a_backend(backend: UdpBackend) -> Backend:
    """Lets mypy check that `UdpBackend` implements the `Backend` protocol."""
    return backend
