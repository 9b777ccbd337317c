"""Authentication of the hardware link (protocol version 2): the key file's rules, sealed packets
against forgery, replay and reordering, between this process and a sim server in its own process
over real UDP sockets; version 1 on loopback still served as before.

A scripted controller (a raw socket here, the packets from `runtime.link.protocol`) plays the
attacker: a packet with a wrong HMAC, a replayed COMMAND, a reordered one, a replayed HELLO, a
version-1 HELLO, each refused (no STATE answers it, the server counts it), while the real session
goes on. Timing: generous waits, no wall-clock assertions; the server's watchdog is set long so
that it never steps by itself during a test.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from runtime.backend import CommandMode, JointCommand
from runtime.errors import InputError
from runtime.link import protocol
from runtime.link.auth import LinkKey, Seal, load_key, new_session
from runtime.link.udp_backend import UdpBackend
from runtime.robot.model import Robot
from runtime.sim import sim_server
from tests.runtime.link_server import (
    REPLY_TIMEOUT_S,
    START_TIMEOUT_S,
    Server,
    patient_backend,
    pd,
    running_server,
)

SILENCE_S = 0.5
"""How long a refused packet is given to (wrongly) produce a STATE."""


@pytest.fixture(scope="module")
def key_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("key") / "link.key"
    path.write_text(os.urandom(32).hex() + "\n")
    path.chmod(0o600)
    return path


@pytest.fixture(scope="module")
def key(key_file: Path) -> LinkKey:
    return load_key(key_file)


@pytest.fixture
def authenticated_server(key_file: Path) -> Iterator[Server]:
    with running_server("--key-file", str(key_file), "--watchdog-ms", "600000") as running:
        yield running


# --------------------------------------------------------------------------- the key file


def test_a_key_file_others_may_read_is_refused(key_file: Path, tmp_path: Path) -> None:
    loose = tmp_path / "loose.key"
    loose.write_text(key_file.read_text())
    loose.chmod(0o644)
    with pytest.raises(InputError) as refused:
        load_key(loose)
    message = str(refused.value)
    assert str(loose) in message and "mode 0644" in message and "chmod 600" in message
    assert key_file.read_text().strip() not in message


@pytest.mark.parametrize(
    ("content", "why"), [("not hex at all", "hex digits"), ("ab" * 16 + "\n", "at least 32")]
)
def test_a_key_that_is_not_long_hex_is_refused(tmp_path: Path, content: str, why: str) -> None:
    path = tmp_path / "bad.key"
    path.write_text(content)
    path.chmod(0o600)
    with pytest.raises(InputError, match=why):
        load_key(path)


def test_the_key_is_never_shown(key: LinkKey, key_file: Path) -> None:
    secret = key_file.read_text().strip()
    for text in (repr(key), str(key), f"{key}", repr(Seal(key, new_session()))):
        assert secret not in text and key.secret.hex() not in text


# --------------------------------------------------------------------------- sealed packets


def _command(key: LinkKey, session: bytes, sequence: int, nq: int = 16) -> bytes:
    command = JointCommand(sequence, CommandMode.TORQUE, np.zeros(nq))
    return protocol.encode_command(sequence, command, 0, seal=Seal(key, session))


def test_a_sealed_packet_round_trips_and_names_its_session(key: LinkKey) -> None:
    session = new_session()
    packet = _command(key, session, 9)
    assert len(packet) == protocol.OVERHEAD_AUTHENTICATED + protocol.payload_size(
        protocol.MessageType.COMMAND, 16
    )
    message = protocol.decode(packet, nq=16, key=key)
    assert isinstance(message, protocol.Command) and message.sequence == 9
    assert protocol.session_of(packet) == session


def test_a_wrong_hmac_a_missing_key_and_version_1_are_refused(key: LinkKey) -> None:
    packet = _command(key, new_session(), 9)
    other = LinkKey(os.urandom(32))
    with pytest.raises(protocol.BadAuthenticationError, match="does not verify"):
        protocol.decode(packet, nq=16, key=other)
    with pytest.raises(protocol.BadVersionError, match="no link key"):
        protocol.decode(packet, nq=16)
    plain = protocol.encode_command(9, JointCommand(9, CommandMode.TORQUE, np.zeros(16)), 0)
    with pytest.raises(protocol.BadAuthenticationError, match="requires authentication"):
        protocol.decode(plain, nq=16, key=key)
    for position in range(len(packet)):  # every single changed byte
        changed = bytearray(packet)
        changed[position] ^= 0x01
        with pytest.raises(protocol.FramingError):
            protocol.decode(bytes(changed), nq=16, key=key)


def test_a_welcome_verifies_only_for_the_hello_it_answers(key: LinkKey) -> None:
    nonce = new_session()
    welcome = protocol.encode_welcome(
        3, 16, "ab" * 32, True, 1_000_000, 20_000_000, seal=Seal(key, new_session(), binding=nonce)
    )
    assert isinstance(protocol.decode(welcome, key=key, binding=nonce), protocol.Welcome)
    with pytest.raises(protocol.BadAuthenticationError):
        protocol.decode(welcome, key=key, binding=new_session())  # a WELCOME recorded earlier


# --------------------------------------------------------------------------- real processes


class ScriptedController:
    """A controller written out packet by packet on a raw UDP socket, authenticated with `key`."""

    def __init__(self, robot: Robot, server: Server, key: LinkKey) -> None:
        self.robot, self.key = robot, key
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.socket.bind(("127.0.0.1", 0))
        self.socket.connect(server.address)
        self.sequence = 0
        self.nonce = new_session()
        self.hello = protocol.encode_hello(0, robot.nq, robot.model_hash, seal=Seal(key, self.nonce))
        self.socket.send(self.hello)
        welcome = self.receive(START_TIMEOUT_S, binding=self.nonce)
        assert isinstance(welcome, protocol.Welcome) and welcome.accepted
        self.session = self.last_session

    def receive(self, timeout_s: float, binding: bytes = b"") -> protocol.Message | None:
        self.socket.settimeout(timeout_s)
        try:
            data = self.socket.recv(65536)
        except TimeoutError:
            return None
        self.last_session = protocol.session_of(data)
        return protocol.decode(data, nq=self.robot.nq, key=self.key, binding=binding)

    def send_command(self, sequence: int, key: LinkKey | None = None) -> bytes:
        packet = _command(key or self.key, self.session, sequence, self.robot.nq)
        self.socket.send(packet)
        return packet

    def state_answering(self, sequence: int) -> bool:
        """Whether the next STATE (within the wait) answers packet `sequence`."""
        message = self.receive(REPLY_TIMEOUT_S)
        return isinstance(message, protocol.State) and message.reply_to == sequence

    def silent(self) -> bool:
        return self.receive(SILENCE_S) is None


def test_forged_replayed_and_reordered_packets_are_refused(
    tulip: Robot, authenticated_server: Server, key: LinkKey, key_file: Path
) -> None:
    robot = ScriptedController(tulip, authenticated_server, key)
    robot.socket.send(protocol.encode_reset(1, tulip.q_standing_rad, seal=Seal(key, robot.session)))
    assert robot.state_answering(1)
    command = robot.send_command(2)
    assert robot.state_answering(2)
    robot.socket.send(command)  # replayed
    assert robot.silent()
    robot.send_command(3, key=LinkKey(os.urandom(32)))  # a wrong HMAC
    assert robot.silent()
    robot.send_command(5)
    assert robot.state_answering(5)
    robot.send_command(4)  # reordered: older than the last one accepted
    assert robot.silent()
    # a recorded HELLO replayed from elsewhere opens a session nobody can use, and takes nothing
    intruder = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    intruder.bind(("127.0.0.1", 0))
    intruder.sendto(robot.hello, authenticated_server.address)
    intruder.settimeout(REPLY_TIMEOUT_S)
    assert protocol.decode(intruder.recv(65536), key=key, binding=robot.nonce)  # a WELCOME to it
    intruder.sendto(command, authenticated_server.address)  # and the recorded COMMAND: another session
    robot.send_command(6)
    assert robot.state_answering(6)  # the controller keeps the robot
    intruder.close()
    robot.socket.send(protocol.encode_bye(7, seal=Seal(key, robot.session)))
    assert authenticated_server.process.wait(START_TIMEOUT_S) == 0
    assert authenticated_server.process.stdout is not None
    output = authenticated_server.process.stdout.read()
    assert "3 commands" in output and "2 stale" in output and "2 unauthenticated" in output, output
    logged = output + authenticated_server.stderr()
    assert "does not verify" in logged and key_file.read_text().strip() not in logged
    robot.socket.close()


def test_the_authenticated_backend_plays_and_a_keyless_one_is_refused(
    tulip: Robot, authenticated_server: Server, key: LinkKey
) -> None:
    with pytest.raises(protocol.LinkTimeoutError):  # version 1 HELLOs get no answer
        UdpBackend(tulip, authenticated_server.address, handshake_timeout_s=1.0)
    with patient_backend(tulip, authenticated_server.address, key=key) as link:
        state = link.reset(tulip.q_standing_rad)
        for k in range(20):
            assert state is not None
            state = link.step(pd(tulip, state, k))
        assert state is not None and link.stats.received == 21 and link.stats.unauthenticated == 0
    assert authenticated_server.process.wait(START_TIMEOUT_S) == 0
    assert "requires authentication" in authenticated_server.stderr()


def test_a_version_1_loopback_peer_is_still_served(tulip: Robot) -> None:
    with running_server() as plain, patient_backend(tulip, plain.address) as link:
        state = link.reset(tulip.q_standing_rad)
        for k in range(20):
            assert state is not None
            state = link.step(pd(tulip, state, k))
        assert state is not None and link.stats.received == 21


def test_remote_use_without_a_key_is_refused(
    tulip: Robot, key_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert sim_server.main(["--host", "0.0.0.0", "--allow-remote", "--port", "0"]) == 2
    assert "--allow-remote needs a link key" in capsys.readouterr().err
    with pytest.raises(protocol.RemoteAddressError, match="needs a link key"):
        UdpBackend(tulip, ("192.0.2.1", 9), allow_remote=True)
    loose = tmp_path / "loose.key"
    loose.write_text(key_file.read_text())
    loose.chmod(0o640)
    assert sim_server.main(["--key-file", str(loose), "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert "mode 0640" in err and key_file.read_text().strip() not in err
    assert sim_server.main(["--key-file", str(tmp_path / "missing.key"), "--port", "0"]) == 2
    assert "cannot read the link key" in capsys.readouterr().err
