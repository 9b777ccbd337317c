"""The team message: what each robot tells its team-mates over UDP, several times a second.

Wire format (64 bytes, little-endian, `struct` format `MESSAGE_FORMAT`; every length [m], angle
[rad], velocity [m/s], time [s]; positions in the field frame of `runtime.soccer.field`):

| offset | type    | field              | meaning                                                    |
|--------|---------|--------------------|------------------------------------------------------------|
| 0      | 4 bytes | magic              | b"GLTM"                                                    |
| 4      | uint8   | version            | `VERSION` (1); a reader refuses other versions             |
| 5      | uint8   | robot_id           | the sender's number in its team, 0..255                    |
| 6      | uint8   | role               | `Role`                                                     |
| 7      | uint8   | flags              | bit 0: the ball estimate is valid; bit 1: the sender fell  |
| 8      | uint32  | sequence           | counts the sender's messages (wraps at 2³²)                |
| 12     | float64 | timestamp_s        | the sender's clock when sent [s]                           |
| 20     | float32 | pose x, y, yaw     | the sender's pose estimate [m, m, rad]                     |
| 32     | float32 | pose_confidence    | 0..1                                                       |
| 36     | float32 | ball x, y          | ball position [m]                                          |
| 44     | float32 | ball vx, vy        | ball velocity [m/s]                                        |
| 52     | float32 | ball_confidence    | 0..1                                                       |
| 56     | float32 | ball_age_s         | time since the sender last saw the ball itself [s]         |
| 60     | uint32  | crc32              | `zlib.crc32` of bytes 0..59                                |

`decode` refuses, each with its own `FramingError` subclass: a wrong length, a wrong magic, another
version, a CRC mismatch, and fields out of range (unknown role, non-finite numbers, confidences
outside 0..1). `TeamSender` and `TeamReceiver` are a UDP pair bound to loopback by default (pass the
team's broadcast address and `broadcast=True` on a real network).
"""

from __future__ import annotations

import math
import socket
import struct
import zlib
from dataclasses import dataclass
from enum import IntEnum

from runtime.errors import (
    BadChecksumError,
    BadFieldError,
    BadLengthError,
    BadMagicError,
    BadVersionError,
    FramingError,
)

MAGIC = b"GLTM"
VERSION = 1
MESSAGE_FORMAT = "<4sBBBBIdffffffffff"
"""Everything before the CRC; the CRC follows as `<I`."""
_BODY = struct.Struct(MESSAGE_FORMAT)
_CRC = struct.Struct("<I")
MESSAGE_SIZE = _BODY.size + _CRC.size
"""Bytes of one message (64)."""
DEFAULT_PORT = 10_210
LOOPBACK = "127.0.0.1"
FLAG_BALL_VALID = 0x01
FLAG_FALLEN = 0x02


class Role(IntEnum):
    """What a robot plays."""

    NONE = 0
    ATTACKER = 1
    DEFENDER = 2
    GOALKEEPER = 3


@dataclass(frozen=True)
class TeamMessage:
    """One robot's report to its team (see the module docstring for units and frames)."""

    robot_id: int
    sequence: int
    timestamp_s: float
    x_m: float
    y_m: float
    yaw_rad: float
    pose_confidence: float
    role: Role = Role.NONE
    ball_valid: bool = False
    ball_x_m: float = 0.0
    ball_y_m: float = 0.0
    ball_vx_m_s: float = 0.0
    ball_vy_m_s: float = 0.0
    ball_confidence: float = 0.0
    ball_age_s: float = math.inf
    fallen: bool = False
    """The sender lies on the ground (its get-up sequence runs, or it gave up): no role, an obstacle."""


def _check(message: TeamMessage) -> None:
    if not 0 <= message.robot_id <= 255:
        raise BadFieldError(f"robot_id must be 0..255, found {message.robot_id}")
    if not 0 <= message.sequence < 2**32:
        raise BadFieldError(f"sequence must be 0..2^32-1, found {message.sequence}")
    numbers = {
        "timestamp_s": message.timestamp_s,
        "x_m": message.x_m,
        "y_m": message.y_m,
        "yaw_rad": message.yaw_rad,
        "ball_x_m": message.ball_x_m,
        "ball_y_m": message.ball_y_m,
        "ball_vx_m_s": message.ball_vx_m_s,
        "ball_vy_m_s": message.ball_vy_m_s,
    }
    for name, value in numbers.items():
        if not math.isfinite(value):
            raise BadFieldError(f"{name} must be finite, found {value}")
    for name, value in (
        ("pose_confidence", message.pose_confidence),
        ("ball_confidence", message.ball_confidence),
    ):
        if not 0.0 <= value <= 1.0:
            raise BadFieldError(f"{name} must be in 0..1, found {value}")
    if math.isnan(message.ball_age_s) or message.ball_age_s < 0:
        raise BadFieldError(f"ball_age_s must be >= 0 (inf: never seen), found {message.ball_age_s}")


def encode(message: TeamMessage) -> bytes:
    """The 64 bytes of a message. Raises `BadFieldError` for fields out of range."""
    _check(message)
    try:
        role = Role(message.role)
    except ValueError as error:
        raise BadFieldError(f"unknown role {message.role}") from error
    try:
        body = _pack(message, role)
    except (OverflowError, struct.error) as error:
        raise BadFieldError(f"a number does not fit its field: {error}") from error
    return body + _CRC.pack(zlib.crc32(body))


def _pack(message: TeamMessage, role: Role) -> bytes:
    return _BODY.pack(
        MAGIC,
        VERSION,
        message.robot_id,
        int(role),
        (FLAG_BALL_VALID if message.ball_valid else 0) | (FLAG_FALLEN if message.fallen else 0),
        message.sequence,
        message.timestamp_s,
        message.x_m,
        message.y_m,
        message.yaw_rad,
        message.pose_confidence,
        message.ball_x_m,
        message.ball_y_m,
        message.ball_vx_m_s,
        message.ball_vy_m_s,
        message.ball_confidence,
        message.ball_age_s,
    )


def decode(data: bytes) -> TeamMessage:
    """The message in a datagram; raises a `FramingError` subclass saying why it was refused."""
    if len(data) != MESSAGE_SIZE:
        raise BadLengthError(f"expected {MESSAGE_SIZE} bytes, found {len(data)}")
    if data[:4] != MAGIC:
        raise BadMagicError(f"expected magic {MAGIC!r}, found {bytes(data[:4])!r}")
    body, (crc,) = data[: _BODY.size], _CRC.unpack(data[_BODY.size :])
    if data[4] != VERSION:
        raise BadVersionError(f"expected version {VERSION}, found {data[4]}")
    if zlib.crc32(body) != crc:
        raise BadChecksumError(
            f"CRC-32 mismatch: computed {zlib.crc32(body):#010x}, message says {crc:#010x}"
        )
    (_, _, robot_id, role, flags, sequence, timestamp, *numbers) = _BODY.unpack(body)
    try:
        role_value = Role(role)
    except ValueError as error:
        raise BadFieldError(f"unknown role {role}") from error
    x, y, yaw, pose_confidence, bx, by, bvx, bvy, ball_confidence, ball_age = numbers
    message = TeamMessage(
        robot_id=robot_id,
        sequence=sequence,
        timestamp_s=timestamp,
        x_m=x,
        y_m=y,
        yaw_rad=yaw,
        pose_confidence=pose_confidence,
        role=role_value,
        ball_valid=bool(flags & FLAG_BALL_VALID),
        ball_x_m=bx,
        ball_y_m=by,
        ball_vx_m_s=bvx,
        ball_vy_m_s=bvy,
        ball_confidence=ball_confidence,
        ball_age_s=ball_age,
        fallen=bool(flags & FLAG_FALLEN),
    )
    _check(message)
    return message


class TeamSender:
    """Sends team messages to (host, port) over UDP; loopback by default."""

    def __init__(self, port: int = DEFAULT_PORT, host: str = LOOPBACK, broadcast: bool = False):
        self.address = (host, port)
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        if broadcast:
            self.socket.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)

    def send(self, message: TeamMessage) -> None:
        self.socket.sendto(encode(message), self.address)

    def close(self) -> None:
        self.socket.close()

    def __enter__(self) -> TeamSender:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


class TeamReceiver:
    """Receives team messages on (host, port) over UDP without blocking; loopback by default, port 0
    for any free one (see `port`). Refused datagrams are counted in `refused` with the last reason in
    `last_error`, never raised: a bad packet from the network must not stop the robot."""

    def __init__(self, port: int = DEFAULT_PORT, host: str = LOOPBACK, ignore_robot_id: int | None = None):
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.socket.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.socket.bind((host, port))
        self.socket.setblocking(False)
        self.ignore_robot_id = ignore_robot_id
        self.refused = 0
        self.last_error: FramingError | None = None

    @property
    def port(self) -> int:
        return int(self.socket.getsockname()[1])

    def receive_all(self, limit: int = 64) -> list[TeamMessage]:
        """Every message waiting (at most `limit`), oldest first; own messages skipped."""
        messages = []
        for _ in range(limit):
            try:
                data = self.socket.recv(2 * MESSAGE_SIZE)
            except BlockingIOError:
                break
            try:
                message = decode(data)
            except FramingError as error:
                self.refused += 1
                self.last_error = error
                continue
            if message.robot_id != self.ignore_robot_id:
                messages.append(message)
        return messages

    def close(self) -> None:
        self.socket.close()

    def __enter__(self) -> TeamReceiver:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()
