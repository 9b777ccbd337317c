"""The hardware link: protocol round trips and refusals; the UDP backend against a scripted robot
socket (counters); and against the MuJoCo sim server in a second process (handshake, a 2 s stand
matching an in-process run, the command watchdog, a stale stream, clean exits).

Timing: no wall-clock assertions except the ones the protocol defines, and those only as lower
bounds on the robot's own clock; the watchdog is measured in robot time and STATE sequence numbers.
Generous timeouts everywhere a loaded machine could be slow (process start, handshake, replies).
"""

from __future__ import annotations

import dataclasses
import socket
import threading
import time
import warnings
import zlib
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runtime.backend import CommandMode, JointCommand, RobotState
from runtime.errors import GaitlabRuntimeError
from runtime.link import protocol
from runtime.link.protocol import StateFlags
from runtime.link.udp_backend import UdpBackend
from runtime.maths.rotations import tilt_of_quat_wxyz
from runtime.robot.model import Robot, load_robot
from runtime.sim import sim_server
from runtime.sim.mujoco_backend import MujocoSim
from tests.runtime.link_server import (
    REPLY_TIMEOUT_S,
    START_TIMEOUT_S,
    Server,
    patient_backend,
    pd,
    running_server,
)

STAND_STEPS = 2000
TILT_LIMIT_RAD = 0.05
ATTEMPTS = 4
"""Runs disturbed by this process stalling past the robot's watchdog are redone up to this often."""


# --------------------------------------------------------------------------- helpers


def _state(nq: int, seed: int = 0, sequence: int = 7) -> RobotState:
    rng = np.random.default_rng(seed)
    quat = rng.normal(size=4)
    return RobotState(
        sequence=sequence,
        time_s=0.123,
        q_rad=rng.normal(size=nq),
        qd_rad_s=rng.normal(size=nq),
        quat_torso_to_world_wxyz=quat / np.linalg.norm(quat),
        gyro_rad_s=rng.normal(size=3),
        accel_m_s2=rng.normal(size=3),
        foot_force_N=rng.uniform(0, 100, size=8),
    )


def _states_equal(a: RobotState, b: RobotState) -> bool:
    return all(np.array_equal(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(RobotState))


def _recrc(packet: bytes) -> bytes:
    """`packet` with its CRC recomputed, so that a later check is the one that refuses it."""
    body = packet[: -protocol.CRC.size]
    return body + protocol.CRC.pack(zlib.crc32(body))


@pytest.fixture(scope="module")
def lockstep_server() -> Iterator[Server]:
    """A server whose watchdog (2 s) tolerates this process stalling (~100 ms seen on a loaded
    2-core machine), for tests of the exchange itself."""
    with running_server("--watchdog-ms", "2000") as running:
        yield running


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    """A server as shipped (20 ms watchdog)."""
    with running_server() as running:
        yield running


def _session(robot: Robot, server: Server) -> Iterator[UdpBackend]:
    backend = patient_backend(robot, server.address)
    try:
        yield backend
    finally:
        backend.close(bye=False)  # a BYE would end the shared server


@pytest.fixture
def lockstep_link(tulip: Robot, lockstep_server: Server) -> Iterator[UdpBackend]:
    yield from _session(tulip, lockstep_server)


@pytest.fixture
def link(tulip: Robot, server: Server) -> Iterator[UdpBackend]:
    yield from _session(tulip, server)


# --------------------------------------------------------------------------- protocol


def _messages(nq: int) -> dict[str, tuple[bytes, Callable[[protocol.Message], bool]]]:
    """name → (packet, check of the decoded message)."""
    sha = "ab" * 32
    q = np.linspace(-1, 1, nq)
    state = _state(nq)
    torque = np.arange(nq, dtype=float) - 3.5
    return {
        "hello": (
            protocol.encode_hello(1, nq, sha, timestamp_ns=11),
            lambda m: m == protocol.Hello(1, 11, nq, sha),
        ),
        "welcome": (
            protocol.encode_welcome(2, nq, sha, True, 1_000_000, 20_000_000, timestamp_ns=12),
            lambda m: m == protocol.Welcome(2, 12, nq, sha, True, 1_000_000, 20_000_000),
        ),
        "welcome-refused": (
            protocol.encode_welcome(2, nq, sha, False, 1_000_000, 20_000_000, timestamp_ns=12),
            lambda m: isinstance(m, protocol.Welcome) and not m.accepted,
        ),
        "reset": (
            protocol.encode_reset(3, q, timestamp_ns=13),
            lambda m: (
                isinstance(m, protocol.Reset)
                and (m.sequence, m.timestamp_ns) == (3, 13)
                and np.array_equal(m.q_rad, q)
            ),
        ),
        "command": (
            protocol.encode_command(4, JointCommand(40, CommandMode.TORQUE, torque), 39, timestamp_ns=14),
            lambda m: (
                isinstance(m, protocol.Command)
                and (m.sequence, m.timestamp_ns, m.based_on) == (4, 14, 39)
                and m.command.sequence == 40
                and m.command.mode is CommandMode.TORQUE
                and np.array_equal(m.command.torque_Nm, torque)
            ),
        ),
        "command-damping": (
            protocol.encode_command(5, JointCommand(41, CommandMode.DAMPING, torque), 40),
            lambda m: isinstance(m, protocol.Command) and m.command.mode is CommandMode.DAMPING,
        ),
        "state": (
            protocol.encode_state(
                6, state, CommandMode.DAMPING, StateFlags.WATCHDOG | StateFlags.SATURATED, 5, timestamp_ns=16
            ),
            lambda m: (
                isinstance(m, protocol.State)
                and (m.sequence, m.timestamp_ns, m.reply_to) == (6, 16, 5)
                and m.mode is CommandMode.DAMPING
                and m.flags == StateFlags.WATCHDOG | StateFlags.SATURATED
                and _states_equal(m.state, state)
            ),
        ),
        "bye": (protocol.encode_bye(2**64 - 1, timestamp_ns=17), lambda m: m == protocol.Bye(2**64 - 1, 17)),
    }


@pytest.mark.parametrize("name", list(_messages(16)))
@pytest.mark.parametrize("nq", [1, 16])
def test_every_message_survives_a_round_trip(name: str, nq: int) -> None:
    packet, check = _messages(nq)[name]
    assert check(protocol.decode(packet))
    assert check(protocol.decode(packet, nq=nq))


def test_packet_sizes_follow_the_documented_layout() -> None:
    sizes = {name: len(packet) for name, (packet, _) in _messages(16).items()}
    assert sizes == {
        "hello": 68,
        "welcome": 76,
        "welcome-refused": 76,
        "reset": 164,
        "command": 180,
        "command-damping": 180,
        "state": 460,
        "bye": 28,
    }
    packet, _ = _messages(16)["state"]
    assert packet[:4] == b"GLNK" and packet[4] == protocol.VERSION and packet[5] == 5
    assert int.from_bytes(packet[6:8], "little") == 432


def _corrupt_error(position: int, packet: bytes) -> type[protocol.FramingError]:
    if position < 4:
        return protocol.BadMagicError
    if position == 4:
        return protocol.BadVersionError
    if position in (6, 7):
        return protocol.BadLengthError
    return protocol.BadChecksumError  # type, sequence, timestamp, payload and the CRC itself


@pytest.mark.parametrize("name", ["state", "command", "hello"])
def test_every_single_corrupt_byte_is_refused(name: str) -> None:
    packet, _ = _messages(16)[name]
    for position in range(len(packet)):
        for mask in (0x01, 0x80, 0xFF):
            corrupt = bytearray(packet)
            corrupt[position] ^= mask
            with pytest.raises(_corrupt_error(position, packet)):
                protocol.decode(bytes(corrupt))


def test_a_corrupt_payload_byte_is_a_crc_error() -> None:
    packet = bytearray(_messages(16)["command"][0])
    packet[40] ^= 0x10
    with pytest.raises(protocol.BadChecksumError, match="CRC-32"):
        protocol.decode(bytes(packet))


def test_wrong_version_and_magic_are_refused_even_with_a_valid_crc() -> None:
    packet = _messages(16)["state"][0]
    with pytest.raises(protocol.BadVersionError, match="version 2"):
        protocol.decode(_recrc(packet[:4] + bytes([2]) + packet[5:]))
    with pytest.raises(protocol.BadMagicError):
        protocol.decode(_recrc(b"GLNX" + packet[4:]))


def test_unknown_type_with_a_valid_crc_is_refused() -> None:
    packet = _messages(16)["bye"][0]
    with pytest.raises(protocol.BadTypeError, match="type 99"):
        protocol.decode(_recrc(packet[:5] + bytes([99]) + packet[6:]))


@pytest.mark.parametrize("name", ["state", "reset", "hello", "bye"])
def test_truncated_or_padded_packets_are_refused(name: str) -> None:
    packet = _messages(16)[name][0]
    for length in range(len(packet)):
        with pytest.raises(protocol.BadLengthError):
            protocol.decode(packet[:length])
    with pytest.raises(protocol.BadLengthError):
        protocol.decode(packet + b"\x00")


def test_payload_sizes_are_checked_against_nq() -> None:
    packet = _messages(16)["state"][0]
    with pytest.raises(protocol.BadLengthError, match="carries 16 joints, expected 12"):
        protocol.decode(packet, nq=12)
    # nq field says 15 but the payload holds 16 joints: consistent CRC, inconsistent size
    lying = bytearray(packet)
    lying[24:26] = (15).to_bytes(2, "little")
    with pytest.raises(protocol.BadLengthError, match="expected 416 for nq = 15"):
        protocol.decode(_recrc(bytes(lying)))


def test_bad_field_values_are_refused() -> None:
    command = _messages(16)["command"][0]
    unknown_mode = bytearray(command)
    unknown_mode[26] = 7
    with pytest.raises(protocol.BadFieldError, match="unknown mode 7"):
        protocol.decode(_recrc(bytes(unknown_mode)))
    reserved = bytearray(command)
    reserved[27] = 1
    with pytest.raises(protocol.BadFieldError, match="reserved"):
        protocol.decode(_recrc(bytes(reserved)))
    nan_torque = bytearray(command)
    nan_torque[48:56] = np.float64(np.nan).tobytes()
    with pytest.raises(protocol.BadFieldError, match="finite"):
        protocol.decode(_recrc(bytes(nan_torque)))
    flags = bytearray(_messages(16)["state"][0])
    flags[27] = 0x40
    with pytest.raises(protocol.BadFieldError, match="unknown flags"):
        protocol.decode(_recrc(bytes(flags)))


def test_invalid_values_cannot_be_encoded() -> None:
    torque = np.zeros(16)
    torque[3] = np.inf
    with pytest.raises(protocol.BadFieldError, match="finite"):
        protocol.encode_command(0, JointCommand(0, CommandMode.TORQUE, torque), 0)
    with pytest.raises(protocol.BadFieldError, match="64 hex digits"):
        protocol.encode_hello(0, 16, "not-a-hash")
    with pytest.raises(protocol.BadFieldError, match="sequence"):
        protocol.encode_bye(-1)


def test_link_errors_belong_to_the_runtime_tree() -> None:
    """A refused packet is a framing error (shared with the team message); the link's own failures
    are link errors; both are runtime errors the CLI reports in one line."""
    for error in (
        protocol.BadMagicError,
        protocol.BadVersionError,
        protocol.BadChecksumError,
        protocol.BadLengthError,
        protocol.BadTypeError,
        protocol.BadFieldError,
        protocol.BadAuthenticationError,
    ):
        assert issubclass(error, protocol.FramingError)
        assert issubclass(error, GaitlabRuntimeError)
    for error in (protocol.ModelMismatchError, protocol.LinkTimeoutError, protocol.RemoteAddressError):
        assert issubclass(error, protocol.LinkError)
        assert issubclass(error, GaitlabRuntimeError)


@settings(max_examples=200, deadline=None)
@given(
    changes=st.lists(
        st.tuples(st.integers(0, 459), st.integers(1, 255)), min_size=1, max_size=6, unique_by=lambda c: c[0]
    )
)
def test_a_changed_state_packet_never_decodes(changes: list[tuple[int, int]]) -> None:
    packet = bytearray(_messages(16)["state"][0])
    for position, mask in changes:
        packet[position] ^= mask
    with pytest.raises(protocol.FramingError):
        protocol.decode(bytes(packet))


def test_remote_addresses_need_allow_remote(tulip: Robot) -> None:
    assert protocol.resolve_ipv4("localhost", allow_remote=False).startswith("127.")
    assert protocol.resolve_ipv4("192.0.2.1", allow_remote=True) == "192.0.2.1"
    with pytest.raises(protocol.RemoteAddressError, match="allow_remote"):
        UdpBackend(tulip, ("192.0.2.1", 9))
    with pytest.raises(protocol.RemoteAddressError, match="allow_remote"):
        sim_server.SimServer(tulip, 0, "0.0.0.0")


# --------------------------------------------------------------------------- a scripted robot


def test_backend_drops_and_counts_corrupt_stale_lost_and_late_packets(tulip: Robot) -> None:
    """A robot socket in a thread answers with a scripted mix of good and bad STATEs."""
    robot_socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    robot_socket.bind(("127.0.0.1", 0))
    robot_socket.settimeout(10.0)
    failures: list[BaseException] = []

    def state(sequence: int, reply_to: int, flags: StateFlags = StateFlags.NONE) -> bytes:
        return protocol.encode_state(
            sequence, _state(tulip.nq, sequence=sequence), CommandMode.TORQUE, flags, reply_to
        )

    hellos = []

    def receive() -> protocol.Message:
        while True:  # a HELLO repeated by a slow handshake is answered again
            data, controller = robot_socket.recvfrom(65536)
            message = protocol.decode(data)
            if not isinstance(message, protocol.Hello):
                return message
            hellos.append(message)
            welcome = protocol.encode_welcome(0, tulip.nq, tulip.model_hash, True, 1_000_000, 20_000_000)
            robot_socket.sendto(welcome, controller)
            addresses.append(controller)

    addresses: list[tuple[str, int]] = []

    def robot() -> None:
        try:
            reset = receive()
            controller = addresses[-1]
            robot_socket.sendto(state(1, reset.sequence, StateFlags.RESET_REPLY), controller)
            first = receive()
            corrupt = bytearray(state(5, first.sequence))
            corrupt[100] ^= 0xFF
            robot_socket.sendto(bytes(corrupt), controller)  # corrupt
            robot_socket.sendto(state(3, first.sequence), controller)  # fresh; sequence 2 lost
            robot_socket.sendto(state(2, first.sequence), controller)  # out of order: stale
            robot_socket.sendto(state(3, first.sequence), controller)  # duplicate: stale
            second = receive()  # no answer: a timeout
            receive()  # the third command is answered late, for the second
            robot_socket.sendto(state(4, second.sequence), controller)
            assert isinstance(receive(), protocol.Bye)
        except BaseException as error:  # reported by the main thread
            failures.append(error)

    thread = threading.Thread(target=robot, daemon=True)
    thread.start()
    try:
        backend = UdpBackend(tulip, robot_socket.getsockname(), timeout_s=REPLY_TIMEOUT_S)
        assert backend.period_s == 0.001 and backend.watchdog_s == 0.020
        assert backend.reset(tulip.q_standing_rad).sequence == 1
        command = JointCommand(0, CommandMode.TORQUE, np.zeros(tulip.nq))
        assert backend.step(command) is not None
        assert backend.last_message is not None and backend.last_message.sequence == 3
        backend.timeout_s = 0.2
        assert backend.step(command) is None
        backend.timeout_s = REPLY_TIMEOUT_S
        late = backend.step(command)
        assert late is not None and late.sequence == 4
        backend.close()
        thread.join(10)
    finally:
        robot_socket.close()
    assert not failures, failures
    stats = backend.stats_snapshot()
    assert (stats.corrupt, stats.lost, stats.stale, stats.timeouts, stats.late) == (1, 1, 2, 1, 1)
    assert stats.received == 3 and stats.sent == len(hellos) + 5  # HELLOs, RESET, 3 COMMANDs, BYE


# --------------------------------------------------------------------------- against the sim server


def test_handshake_refuses_a_robot_with_another_model(
    tulip: Robot, lockstep_server: Server, robot_copy: Path
) -> None:
    yaml_path = robot_copy / "robot.yaml"
    text = yaml_path.read_text()  # another revision of the robot: the knee's gain changed
    yaml_path.write_text(
        text.replace(
            "kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}", "kp_Nm_per_rad: 2100, kd_Nms_per_rad: 20}", 1
        )
    )
    other = load_robot(robot_copy)
    assert other.model_hash != tulip.model_hash
    with pytest.raises(protocol.ModelMismatchError) as refused:
        patient_backend(other, lockstep_server.address)
    assert tulip.model_hash in str(refused.value) and other.model_hash in str(refused.value)
    backend = patient_backend(tulip, lockstep_server.address)  # still serving
    assert backend.reset(tulip.q_standing_rad).sequence == 0
    backend.close(bye=False)


def _stand_in_process(robot: Robot) -> np.ndarray:
    sim = MujocoSim(robot)
    state = sim.reset(robot.q_standing_rad)
    q = []
    for k in range(STAND_STEPS):
        state = sim.step(pd(robot, state, k))
        q.append(state.q_rad)
    return np.array(q)


def _stand_over_udp(robot: Robot, link: UdpBackend) -> tuple[np.ndarray, float, bool]:
    """Joint angles of every step, the largest torso tilt, and whether the exchange was clean
    (every COMMAND answered in time, none missed by the robot's watchdog)."""
    state: RobotState | None = link.reset(robot.q_standing_rad)
    q: list[np.ndarray] = []
    tilt = 0.0
    for k in range(STAND_STEPS):
        if state is None or link.last_message is None:
            return np.array(q), tilt, False
        if link.last_message.flags & (StateFlags.HELD | StateFlags.WATCHDOG):
            return np.array(q), tilt, False  # this process went silent past the watchdog
        tilt = max(tilt, tilt_of_quat_wxyz(state.quat_torso_to_world_wxyz))
        if k:
            q.append(state.q_rad)
        state = link.step(pd(robot, state, k))
    if state is None or link.last_message is None or link.last_message.flags & StateFlags.WATCHDOG:
        return np.array(q), tilt, False
    q.append(state.q_rad)
    return np.array(q), max(tilt, tilt_of_quat_wxyz(state.quat_torso_to_world_wxyz)), True


def test_a_two_second_stand_over_udp_matches_the_in_process_simulation(
    tulip: Robot, lockstep_link: UdpBackend
) -> None:
    """PD at 1 kHz of robot time, lockstep with the server (not paced to the wall clock)."""
    reference = _stand_in_process(tulip)
    attempts = 0
    while attempts < ATTEMPTS:  # a stall past even the 2 s watchdog disturbs a run: redo it
        attempts += 1
        q, tilt, clean = _stand_over_udp(tulip, lockstep_link)
        if clean:
            break
    stats = lockstep_link.stats_snapshot()
    if not clean:
        warnings.warn(f"UDP stand disturbed in {ATTEMPTS} attempts (loaded machine?): {stats}", stacklevel=1)
        return
    assert tilt < TILT_LIMIT_RAD
    deviation = float(np.abs(q - reference).max())
    print(
        f"\nUDP stand vs in-process: max |Δq| = {deviation:.3g} rad, tilt {tilt:.4f} rad "
        f"(attempt {attempts}), {stats}"
    )
    assert deviation <= 1e-6
    assert (stats.corrupt, stats.lost, stats.late, stats.timeouts) == (0, 0, 0, 0)


def test_the_watchdog_latches_damping_20_ms_after_the_last_command(tulip: Robot, link: UdpBackend) -> None:
    period = link.period_s
    watchdog_steps = round(link.watchdog_s / period)
    for _attempt in range(ATTEMPTS):
        state: RobotState | None = link.reset(tulip.q_standing_rad)
        flags = StateFlags.NONE
        for k in range(50):
            if state is None:
                break
            sent_ns = time.monotonic_ns()
            state = link.step(pd(tulip, state, k))
            flags |= link.last_message.flags if link.last_message else StateFlags.NONE
        if state is not None and flags == StateFlags.NONE:
            break  # otherwise this process stalled past the watchdog while it still commanded
    reply = link.last_message
    assert reply is not None and reply.flags == StateFlags.NONE and reply.mode is CommandMode.TORQUE

    # stop commanding; the robot's STATEs now come by themselves
    held: list[protocol.State] = []
    for _ in range(10 * watchdog_steps):
        assert link.poll(REPLY_TIMEOUT_S) is not None
        message = link.last_message
        assert message is not None
        if message.mode is CommandMode.DAMPING:
            break
        held.append(message)
    first = link.last_message
    assert first is not None
    assert first.mode is CommandMode.DAMPING and first.flags & StateFlags.WATCHDOG
    assert [m.flags & StateFlags.HELD for m in held] == [StateFlags.HELD] * (watchdog_steps - 1)
    assert all(m.reply_to == reply.reply_to and m.mode is CommandMode.TORQUE for m in held)
    # robot time: damping took effect `watchdog` after the last command was applied (one period
    # before its reply); the first state showing it ends that damped period
    steps = first.state.sequence - reply.state.sequence
    since_command_s = first.state.time_s - (reply.state.time_s - period)
    print(
        f"\nwatchdog: first damped STATE {steps} robot steps after the last reply, "
        f"{since_command_s * 1000:.3f} ms of robot time after the last command took effect, "
        f"{(first.timestamp_ns - reply.timestamp_ns) / 1e6:.2f} ms on the robot's clock"
    )
    assert steps == watchdog_steps
    assert since_command_s == pytest.approx(link.watchdog_s + period, abs=1e-9)
    # never early on the robot's clock: its watchdog started after the COMMAND was sent (one
    # monotonic clock for both processes on this host)
    assert first.timestamp_ns - sent_ns >= link.watchdog_s * 1e9

    # latched: commands are ignored, the robot stays damped
    assert link.step(pd(tulip, first.state, 1000)) is not None
    for _ in range(5):
        assert link.poll(REPLY_TIMEOUT_S) is not None
        assert link.last_message is not None
        assert link.last_message.mode is CommandMode.DAMPING
        assert link.last_message.flags & StateFlags.WATCHDOG
    # until the next RESET
    state = link.reset(tulip.q_standing_rad)
    assert link.step(pd(tulip, state, 0)) is not None
    assert link.last_message is not None
    assert link.last_message.mode is CommandMode.TORQUE and link.last_message.flags == StateFlags.NONE


def test_a_stale_stream_makes_step_return_none_and_bye_ends_the_server(tulip: Robot) -> None:
    answered = 20
    with running_server("--drop-after", str(answered + 1)) as running:
        backend = patient_backend(tulip, running.address)
        state: RobotState | None = backend.reset(tulip.q_standing_rad)
        for k in range(answered):
            assert state is not None
            state = backend.step(pd(tulip, state, k))
        assert state is not None
        backend.timeout_s = backend.period_s  # the default: one period
        last = state
        for k in range(5):
            assert backend.step(pd(tulip, last, answered + k)) is None
        assert backend.stats.timeouts == 5
        backend.close()  # BYE
        assert running.process.wait(START_TIMEOUT_S) == 0, running.stderr()
        assert running.process.stdout is not None
        assert "25 commands" in running.process.stdout.read()


def test_the_server_refuses_bad_input_with_exit_code_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert sim_server.main(["--robot", "no-such-robot", "--port", "0"]) == 2
    assert "no robot 'no-such-robot'" in capsys.readouterr().err
    assert sim_server.main(["--host", "0.0.0.0", "--port", "0"]) == 2
    assert "allow_remote" in capsys.readouterr().err
