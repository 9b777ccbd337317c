"""The hardware-link protocol: fixed-size little-endian packets over UDP, built with `struct` (no
pickle). docs/hardware-protocol.md is the reference; this module is its one implementation, for
both ends.

Version 1 (loopback): a 24-byte header, a payload whose size follows from the message type (and
nq), and a CRC-32 (`zlib.crc32`) of header + payload:

    header  magic b"GLNK", version u8, type u8, payload_length u16,
            sequence u64 (the sender's packet counter, +1 per packet, never reset),
            timestamp_ns u64 (the sender's monotonic clock when it sent the packet)
    payload see the `encode_*` functions
    crc32   u32 over every byte before it

Version 2 (authenticated, `runtime.link.auth`): the same header with version 2, a 16-byte session,
the payload, and an HMAC-SHA256 tag (32 bytes) of (binding +) header + session + payload in place
of the CRC. The `encode_*` functions write version 2 when given a `Seal`; `decode` with a `key`
accepts only version 2, without one only version 1.

`decode` returns one of the message classes below or raises a `FramingError` subclass; it never
returns a packet it could not check completely.
"""

from __future__ import annotations

import enum
import ipaddress
import socket
import struct
import time
import zlib
from dataclasses import dataclass

import numpy as np

from runtime.backend import CommandMode, JointCommand, RobotState
from runtime.errors import (
    BadChecksumError,
    BadFieldError,
    BadLengthError,
    BadMagicError,
    BadVersionError,
    FramingError,
    GaitlabRuntimeError,
)
from runtime.link.auth import NO_BINDING, SESSION_BYTES, TAG_BYTES, LinkKey, Seal

MAGIC = b"GLNK"
VERSION = 1
VERSION_AUTHENTICATED = 2
HEADER = struct.Struct("<4sBBHQQ")
"""magic, version, message type, payload length [bytes], sequence, timestamp [ns]."""
CRC = struct.Struct("<I")
OVERHEAD = HEADER.size + CRC.size
"""Bytes of every version-1 packet that are not payload (28)."""
OVERHEAD_AUTHENTICATED = HEADER.size + SESSION_BYTES + TAG_BYTES
"""Bytes of every version-2 packet that are not payload (72)."""
MAX_NQ = 1024
"""Most joints a packet may carry (keeps every packet well under the 65 507-byte UDP limit)."""
FOOT_SENSORS = 8
"""Touch sensors carried by STATE: left foot corners 0–3, then right foot corners 0–3."""
SHA256_BYTES = 32
U64_MAX = 2**64 - 1
DEFAULT_PORT = 47_100
"""Port of the robot side when none is configured."""

_HELLO = struct.Struct("<HHI32s")
"""nq, reserved, reserved, robot model SHA-256."""
_WELCOME = struct.Struct("<HBBIQ32s")
"""nq, accepted, reserved, period [ns], watchdog [ns], robot model SHA-256."""
_RESET = struct.Struct("<HHI")
"""nq, reserved, reserved; then q [rad] × nq."""
_COMMAND = struct.Struct("<HBBIQQ")
"""nq, mode, reserved, reserved, command sequence, sequence of the STATE it was computed from."""
_STATE = struct.Struct("<HBBIQQd4d3d3d8d")
"""nq, mode, flags, reserved, state sequence, reply_to, time [s], quat wxyz, gyro [rad/s],
accel [m/s²], foot forces [N] × 8; then q [rad] × nq, q̇ [rad/s] × nq."""


class MessageType(enum.IntEnum):
    """The `type` byte of the header."""

    HELLO = 1
    """Controller → robot: who I am (nq, model hash). Answered by WELCOME."""
    WELCOME = 2
    """Robot → controller: who the robot is, and whether it accepted the HELLO."""
    RESET = 3
    """Controller → robot: put the robot at these joint angles; answered by a STATE."""
    COMMAND = 4
    """Controller → robot: torques for one period; answered by a STATE."""
    STATE = 5
    """Robot → controller: the measured state after a step (or after a RESET)."""
    BYE = 6
    """Controller → robot: the session is over."""


class StateFlags(enum.IntFlag):
    """The `flags` byte of a STATE."""

    NONE = 0
    RESET_REPLY = 1
    """This STATE answers a RESET (`reply_to` is the RESET's sequence)."""
    HELD = 2
    """No fresh COMMAND for this step: the robot held the last one (the watchdog is running)."""
    WATCHDOG = 4
    """Damping latched by the command watchdog; it stays until the next RESET."""
    SATURATED = 8
    """The robot clipped at least one commanded torque at its limit in this step."""


_KNOWN_FLAGS = int(StateFlags.RESET_REPLY | StateFlags.HELD | StateFlags.WATCHDOG | StateFlags.SATURATED)


# --------------------------------------------------------------------------- errors


class LinkError(GaitlabRuntimeError):
    """Base of every error of the hardware link."""


class BadTypeError(FramingError):
    """Unknown message type."""


class BadAuthenticationError(FramingError):
    """A packet that does not verify under the link key (wrong key, forged or corrupted), or an
    unauthenticated (version 1) packet where a key is configured."""


class HandshakeError(LinkError):
    """The HELLO/WELCOME handshake failed."""


class ModelMismatchError(HandshakeError):
    """The robot runs another robot model (hash) or joint count than the controller."""


class LinkTimeoutError(LinkError, TimeoutError):
    """The robot did not answer a HELLO or RESET in time (also a `TimeoutError`)."""


class RemoteAddressError(LinkError):
    """A non-loopback address was given without `allow_remote=True`."""


# --------------------------------------------------------------------------- messages


@dataclass(frozen=True)
class Hello:
    """Controller → robot handshake."""

    sequence: int
    timestamp_ns: int
    nq: int
    model_sha256: str
    """Hex SHA-256 of the controller's robot model (`Robot.model_hash`)."""


@dataclass(frozen=True)
class Welcome:
    """Robot → controller handshake answer."""

    sequence: int
    timestamp_ns: int
    nq: int
    model_sha256: str
    accepted: bool
    """False when the HELLO's nq or hash differ from the robot's: it ignores that controller."""
    period_ns: int
    """Control period of the robot [ns]."""
    watchdog_ns: int
    """Command watchdog: without a COMMAND for this long the robot latches damping [ns]."""


@dataclass(frozen=True, eq=False)
class Reset:
    """Controller → robot: stand at `q_rad` [rad], at rest."""

    sequence: int
    timestamp_ns: int
    q_rad: np.ndarray


@dataclass(frozen=True, eq=False)
class Command:
    """Controller → robot: one period of torques (`command.sequence` is the controller's count)."""

    sequence: int
    timestamp_ns: int
    command: JointCommand
    based_on: int
    """Header sequence of the STATE the command was computed from."""


@dataclass(frozen=True, eq=False)
class State:
    """Robot → controller: the state after a step, with how the robot produced it."""

    sequence: int
    timestamp_ns: int
    state: RobotState
    mode: CommandMode
    """What the robot applied during the step that ended in this state."""
    flags: StateFlags
    reply_to: int
    """Header sequence of the COMMAND applied in that step (also when HELD), or of the RESET."""


@dataclass(frozen=True)
class Bye:
    """Controller → robot: end of session."""

    sequence: int
    timestamp_ns: int


Message = Hello | Welcome | Reset | Command | State | Bye


# --------------------------------------------------------------------------- encoding


def _now_ns(timestamp_ns: int | None) -> int:
    return time.monotonic_ns() if timestamp_ns is None else timestamp_ns


def _check_u64(name: str, value: int) -> int:
    if not 0 <= value <= U64_MAX:
        raise BadFieldError(f"{name} must be an integer in [0, 2^64), found {value}")
    return int(value)


def _check_nq(nq: int) -> int:
    if not 1 <= nq <= MAX_NQ:
        raise BadFieldError(f"nq must be in [1, {MAX_NQ}], found {nq}")
    return nq


def _vector(name: str, values: np.ndarray, size: int, finite: bool) -> np.ndarray:
    array = np.asarray(values, dtype="<f8")
    if array.shape != (size,):
        raise BadFieldError(f"{name} must have shape ({size},), found {array.shape}")
    if finite and not np.all(np.isfinite(array)):
        raise BadFieldError(f"{name} must be finite, found {array.tolist()}")
    return array


def _sha_bytes(model_sha256: str) -> bytes:
    try:
        raw = bytes.fromhex(model_sha256)
    except ValueError:
        raw = b""
    if len(raw) != SHA256_BYTES:
        raise BadFieldError(f"model hash must be 64 hex digits (SHA-256), found {model_sha256!r}")
    return raw


def _packet(
    message_type: MessageType, sequence: int, timestamp_ns: int | None, payload: bytes, seal: Seal | None
) -> bytes:
    header = HEADER.pack(
        MAGIC,
        VERSION if seal is None else VERSION_AUTHENTICATED,
        int(message_type),
        len(payload),
        _check_u64("sequence", sequence),
        _check_u64("timestamp_ns", _now_ns(timestamp_ns)),
    )
    if seal is None:
        body = header + payload
        return body + CRC.pack(zlib.crc32(body))
    if len(seal.session) != SESSION_BYTES:
        raise BadFieldError(f"session must be {SESSION_BYTES} bytes, found {len(seal.session)}")
    body = header + seal.session + payload
    return body + seal.key.tag(seal.binding, body)


def encode_hello(
    sequence: int, nq: int, model_sha256: str, timestamp_ns: int | None = None, seal: Seal | None = None
) -> bytes:
    """HELLO: the controller's joint count and robot model hash (hex SHA-256). Sealed, its session
    field is the controller's nonce, which the WELCOME's tag binds."""
    payload = _HELLO.pack(_check_nq(nq), 0, 0, _sha_bytes(model_sha256))
    return _packet(MessageType.HELLO, sequence, timestamp_ns, payload, seal)


def encode_welcome(
    sequence: int,
    nq: int,
    model_sha256: str,
    accepted: bool,
    period_ns: int,
    watchdog_ns: int,
    timestamp_ns: int | None = None,
    seal: Seal | None = None,
) -> bytes:
    """WELCOME: the robot's joint count, model hash, control period and watchdog [ns]. Sealed, its
    session field is the session the robot opens, and its binding the HELLO's nonce."""
    if not 0 < period_ns < 2**32:
        raise BadFieldError(f"period_ns must be in (0, 2^32) ns, found {period_ns}")
    if not 0 < watchdog_ns <= U64_MAX:
        raise BadFieldError(f"watchdog_ns must be in (0, 2^64) ns, found {watchdog_ns}")
    payload = _WELCOME.pack(
        _check_nq(nq), int(bool(accepted)), 0, period_ns, watchdog_ns, _sha_bytes(model_sha256)
    )
    return _packet(MessageType.WELCOME, sequence, timestamp_ns, payload, seal)


def encode_reset(
    sequence: int, q_rad: np.ndarray, timestamp_ns: int | None = None, seal: Seal | None = None
) -> bytes:
    """RESET: joint angles to stand at [rad]; they must be finite."""
    nq = _check_nq(int(np.size(q_rad)))
    q = _vector("q_rad", q_rad, nq, finite=True)
    return _packet(MessageType.RESET, sequence, timestamp_ns, _RESET.pack(nq, 0, 0) + q.tobytes(), seal)


def encode_command(
    sequence: int,
    command: JointCommand,
    based_on: int,
    timestamp_ns: int | None = None,
    seal: Seal | None = None,
) -> bytes:
    """COMMAND: mode and torques [N·m] (finite), with the STATE sequence they were computed from."""
    nq = _check_nq(int(np.size(command.torque_Nm)))
    torque = _vector("torque_Nm", command.torque_Nm, nq, finite=True)
    mode = CommandMode(command.mode)
    head = _COMMAND.pack(
        nq,
        int(mode),
        0,
        0,
        _check_u64("command.sequence", command.sequence),
        _check_u64("based_on", based_on),
    )
    return _packet(MessageType.COMMAND, sequence, timestamp_ns, head + torque.tobytes(), seal)


def encode_state(
    sequence: int,
    state: RobotState,
    mode: CommandMode,
    flags: StateFlags,
    reply_to: int,
    timestamp_ns: int | None = None,
    seal: Seal | None = None,
) -> bytes:
    """STATE: a `RobotState` (float64 throughout, so it crosses the link bit for bit)."""
    nq = _check_nq(int(np.size(state.q_rad)))
    if int(flags) & ~_KNOWN_FLAGS:
        raise BadFieldError(f"unknown state flags {int(flags):#x}")
    head = _STATE.pack(
        nq,
        int(CommandMode(mode)),
        int(flags),
        0,
        _check_u64("state.sequence", state.sequence),
        _check_u64("reply_to", reply_to),
        float(state.time_s),
        *_vector("quat_torso_to_world_wxyz", state.quat_torso_to_world_wxyz, 4, finite=False),
        *_vector("gyro_rad_s", state.gyro_rad_s, 3, finite=False),
        *_vector("accel_m_s2", state.accel_m_s2, 3, finite=False),
        *_vector("foot_force_N", state.foot_force_N, FOOT_SENSORS, finite=False),
    )
    q = _vector("q_rad", state.q_rad, nq, finite=False)
    qd = _vector("qd_rad_s", state.qd_rad_s, nq, finite=False)
    return _packet(MessageType.STATE, sequence, timestamp_ns, head + q.tobytes() + qd.tobytes(), seal)


def encode_bye(sequence: int, timestamp_ns: int | None = None, seal: Seal | None = None) -> bytes:
    """BYE: no payload."""
    return _packet(MessageType.BYE, sequence, timestamp_ns, b"", seal)


# --------------------------------------------------------------------------- decoding


def payload_size(message_type: MessageType, nq: int) -> int:
    """Payload size [bytes] of a message type carrying `nq` joints."""
    sizes = {
        MessageType.HELLO: _HELLO.size,
        MessageType.WELCOME: _WELCOME.size,
        MessageType.RESET: _RESET.size + 8 * nq,
        MessageType.COMMAND: _COMMAND.size + 8 * nq,
        MessageType.STATE: _STATE.size + 16 * nq,
        MessageType.BYE: 0,
    }
    return sizes[message_type]


def _joint_count(message_type: MessageType, payload: bytes, nq: int | None) -> int:
    """nq read from a joint-carrying payload, checked against `nq` and the payload's size."""
    if len(payload) < 2:
        raise BadLengthError(f"{message_type.name} payload of {len(payload)} bytes has no nq field")
    (found,) = struct.unpack_from("<H", payload)
    if not 1 <= found <= MAX_NQ:
        raise BadFieldError(f"{message_type.name} carries nq = {found}, expected 1 to {MAX_NQ}")
    if nq is not None and found != nq:
        raise BadLengthError(f"{message_type.name} carries {found} joints, expected {nq}")
    expected = payload_size(message_type, found)
    if len(payload) != expected:
        raise BadLengthError(
            f"{message_type.name} payload is {len(payload)} bytes, expected {expected} for nq = {found}"
        )
    return found


def _reserved_zero(message_type: MessageType, **fields: int) -> None:
    for name, value in fields.items():
        if value:
            raise BadFieldError(f"{message_type.name} reserved field {name} is {value:#x}, expected 0")


def _mode(message_type: MessageType, value: int) -> CommandMode:
    try:
        return CommandMode(value)
    except ValueError:
        raise BadFieldError(f"{message_type.name} has unknown mode {value}") from None


def _floats(payload: bytes, offset: int, count: int) -> np.ndarray:
    return np.frombuffer(payload, dtype="<f8", count=count, offset=offset).astype(np.float64)


def session_of(packet: bytes) -> bytes:
    """The session field of a version-2 packet (b"" for version 1); read it after `decode`."""
    if len(packet) < HEADER.size + SESSION_BYTES or packet[4] != VERSION_AUTHENTICATED:
        return b""
    return bytes(packet[HEADER.size : HEADER.size + SESSION_BYTES])


def _unframe(data: bytes, key: LinkKey | None, binding: bytes) -> tuple[int, int, int, bytes]:
    """(type byte, sequence, timestamp [ns], payload) of a datagram whose framing and CRC (version 1)
    or tag (version 2, with `key`; a WELCOME's tag also covers `binding`) are right."""
    if len(data) < OVERHEAD:
        raise BadLengthError(f"packet of {len(data)} bytes is shorter than the {OVERHEAD}-byte minimum")
    magic, version, type_byte, length, sequence, timestamp_ns = HEADER.unpack_from(data)
    if magic != MAGIC:
        raise BadMagicError(f"magic {magic!r}, expected {MAGIC!r}")
    if version == VERSION and key is not None:
        raise BadAuthenticationError(
            f"unauthenticated protocol version {VERSION} packet: this side requires authentication "
            f"(version {VERSION_AUTHENTICATED}, a link key)"
        )
    if version == VERSION_AUTHENTICATED and key is None:
        raise BadVersionError(
            f"authenticated protocol version {VERSION_AUTHENTICATED} packet, but this side has no link key"
        )
    if version not in (VERSION, VERSION_AUTHENTICATED):
        raise BadVersionError(
            f"protocol version {version}, this side speaks version {VERSION_AUTHENTICATED if key else VERSION}"
        )
    overhead = OVERHEAD if key is None else OVERHEAD_AUTHENTICATED
    if len(data) != overhead + length:
        raise BadLengthError(f"packet of {len(data)} bytes, its header announces {overhead + length}")
    if key is None:
        (crc,) = CRC.unpack_from(data, HEADER.size + length)
        computed = zlib.crc32(data[: HEADER.size + length])
        if crc != computed:
            raise BadChecksumError(f"CRC-32 {crc:#010x}, computed {computed:#010x}")
        return type_byte, sequence, timestamp_ns, data[HEADER.size : HEADER.size + length]
    bound = binding if type_byte == MessageType.WELCOME else NO_BINDING
    if not key.verifies(data[-TAG_BYTES:], bound, data[:-TAG_BYTES]):
        raise BadAuthenticationError(
            "HMAC-SHA256 tag does not verify: another key, or a forged or corrupted packet"
        )
    start = HEADER.size + SESSION_BYTES
    return type_byte, sequence, timestamp_ns, data[start : start + length]


def decode(
    packet: bytes, nq: int | None = None, key: LinkKey | None = None, binding: bytes = NO_BINDING
) -> Message:
    """Check and decode one datagram. `nq`, when given (from the handshake or configuration), is
    the joint count RESET, COMMAND and STATE must carry. With `key`, only authenticated (version 2)
    packets whose tag verifies are accepted, a WELCOME's bound to `binding` (the nonce of the HELLO
    it answers); without, only version 1. Raises a `FramingError` subclass."""
    type_byte, sequence, timestamp_ns, payload = _unframe(bytes(packet), key, binding)
    try:
        message_type = MessageType(type_byte)
    except ValueError:
        raise BadTypeError(f"unknown message type {type_byte}") from None

    if message_type is MessageType.BYE:
        if payload:
            raise BadLengthError(f"BYE carries {len(payload)} payload bytes, expected 0")
        return Bye(sequence, timestamp_ns)
    if message_type is MessageType.HELLO:
        if len(payload) != _HELLO.size:
            raise BadLengthError(f"HELLO payload is {len(payload)} bytes, expected {_HELLO.size}")
        found_nq, r1, r2, sha = _HELLO.unpack(payload)
        _reserved_zero(message_type, reserved_2=r1, reserved_4=r2)
        return Hello(sequence, timestamp_ns, _check_decoded_nq(message_type, found_nq), sha.hex())
    if message_type is MessageType.WELCOME:
        if len(payload) != _WELCOME.size:
            raise BadLengthError(f"WELCOME payload is {len(payload)} bytes, expected {_WELCOME.size}")
        found_nq, accepted, r1, period_ns, watchdog_ns, sha = _WELCOME.unpack(payload)
        _reserved_zero(message_type, reserved_3=r1)
        if accepted not in (0, 1):
            raise BadFieldError(f"WELCOME accepted is {accepted}, expected 0 or 1")
        if period_ns == 0 or watchdog_ns == 0:
            raise BadFieldError("WELCOME period and watchdog must be positive")
        return Welcome(
            sequence,
            timestamp_ns,
            _check_decoded_nq(message_type, found_nq),
            sha.hex(),
            bool(accepted),
            period_ns,
            watchdog_ns,
        )

    joints = _joint_count(message_type, payload, nq)
    if message_type is MessageType.RESET:
        _, r1, r2 = _RESET.unpack_from(payload)
        _reserved_zero(message_type, reserved_2=r1, reserved_4=r2)
        q = _floats(payload, _RESET.size, joints)
        if not np.all(np.isfinite(q)):
            raise BadFieldError("RESET joint angles must be finite")
        return Reset(sequence, timestamp_ns, q)
    if message_type is MessageType.COMMAND:
        _, mode_byte, r1, r2, command_sequence, based_on = _COMMAND.unpack_from(payload)
        _reserved_zero(message_type, reserved_3=r1, reserved_4=r2)
        mode = _mode(message_type, mode_byte)
        torque = _floats(payload, _COMMAND.size, joints)
        if not np.all(np.isfinite(torque)):
            raise BadFieldError("COMMAND torques must be finite")
        return Command(sequence, timestamp_ns, JointCommand(command_sequence, mode, torque), based_on)
    # STATE
    fields = _STATE.unpack_from(payload)
    _, mode_byte, flag_bits, r1, state_sequence, reply_to, time_s = fields[:7]
    _reserved_zero(message_type, reserved_4=r1)
    mode = _mode(message_type, mode_byte)
    if flag_bits & ~_KNOWN_FLAGS:
        raise BadFieldError(f"STATE has unknown flags {flag_bits:#04x}")
    numbers = np.array(fields[7:], dtype=np.float64)
    state = RobotState(
        sequence=state_sequence,
        time_s=time_s,
        q_rad=_floats(payload, _STATE.size, joints),
        qd_rad_s=_floats(payload, _STATE.size + 8 * joints, joints),
        quat_torso_to_world_wxyz=numbers[0:4],
        gyro_rad_s=numbers[4:7],
        accel_m_s2=numbers[7:10],
        foot_force_N=numbers[10:18],
    )
    return State(sequence, timestamp_ns, state, mode, StateFlags(flag_bits), reply_to)


def _check_decoded_nq(message_type: MessageType, nq: int) -> int:
    if not 1 <= nq <= MAX_NQ:
        raise BadFieldError(f"{message_type.name} carries nq = {nq}, expected 1 to {MAX_NQ}")
    return nq


# --------------------------------------------------------------------------- transport helpers


def resolve_ipv4(host: str, allow_remote: bool) -> str:
    """The IPv4 address of `host`; anything but loopback (127.0.0.0/8) needs `allow_remote`."""
    try:
        address = ipaddress.IPv4Address(host)
    except ValueError:
        try:
            address = ipaddress.IPv4Address(socket.gethostbyname(host))
        except OSError as error:
            raise LinkError(f"cannot resolve host {host!r} to an IPv4 address: {error}") from None
    if not address.is_loopback and not allow_remote:
        raise RemoteAddressError(
            f"{host} ({address}) is not a loopback address; pass allow_remote=True (--allow-remote) "
            "to use the link over a network"
        )
    return str(address)
