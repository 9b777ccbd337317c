"""The balance loop in MuJoCo (issue 14): the measured ZMP of both feet from the corner force sensors
against MuJoCo's own contact forces, the attitude estimator against MuJoCo's true attitude over a
walk with sensor noise, the stabilized walk still doing what its table says, and sensor faults that
never let a non-finite command reach an actuator."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pytest

from runtime.backend import JointCommand, RobotState
from runtime.balance.estimation import AttitudeEstimator, foot_pressure, zmp_of_feet
from runtime.balance.loop import BalanceLoop
from runtime.balance.plan import BalancePlan
from runtime.playback import planned_displacement
from runtime.player import RAMP_S, PlaybackResult, Player
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.safety import SafetyState
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import JointTable
from runtime.table_validation import load_sequence

WALK = "walk_forward_short"
GYRO_NOISE_RAD_S = 0.005
"""White gyro noise per 1 kHz sample (0.3 °/s: a MEMS gyro's 0.01 °/s/√Hz)."""
GYRO_BIAS_RAD_S = np.radians([0.5, -0.5, 0.3])
ACCEL_NOISE_M_S2 = 0.05
"""White accelerometer noise per sample."""


class _Recorder:
    """`each_period` of a walk: every 10th period, the touch-sensor ZMP and MuJoCo's contact ZMP; every
    period, the IMU readings and the true attitude (all from the same forward pass as the state)."""

    def __init__(self, sim: MujocoSim, robot: Robot):
        self.sim, self.robot = sim, robot
        self.corners = [robot.contact_corners_in_sole_m(side)[:, :2] for side in SIDES]
        self.soles = [robot.sole_frame(side) for side in SIDES]
        self.floor = sim.model.geom("floor").id
        self.measured: list[np.ndarray] = []
        self.oracle: list[np.ndarray] = []
        self.gyro: list[np.ndarray] = []
        self.accel: list[np.ndarray] = []
        self.truth: list[np.ndarray] = []

    def __call__(self, k: int, state: RobotState) -> None:
        self.gyro.append(state.gyro_rad_s)
        self.accel.append(state.accel_m_s2)
        self.truth.append(state.quat_torso_to_world_wxyz)
        if k % 10 or k == 0:
            return
        data = self.sim.data
        poses = []
        for sole in self.soles:
            site = data.site(sole)
            pose = np.eye(4)
            pose[:3, :3], pose[:3, 3] = site.xmat.reshape(3, 3), site.xpos
            poses.append(pose)
        pressures = tuple(
            foot_pressure(state.foot_force_N[4 * j : 4 * j + 4], self.corners[j]) for j in range(2)
        )
        measured = zmp_of_feet((pressures[0], pressures[1]), (poses[0], poses[1]))
        force6 = np.zeros(6)
        weighted, total = np.zeros(2), 0.0
        for i in range(data.ncon):
            contact = data.contact[i]
            if self.floor not in (contact.geom1, contact.geom2):
                continue
            mujoco.mj_contactForce(self.sim.model, data, i, force6)
            world = contact.frame.reshape(3, 3).T @ force6[:3]
            weighted += abs(world[2]) * contact.pos[:2]
            total += abs(world[2])
        if measured is not None and total > 50.0:
            self.measured.append(measured)
            self.oracle.append(weighted / total)


@pytest.fixture(scope="module")
def stabilized_walk(
    exported_tables: Path, tulip: Robot
) -> tuple[list[JointTable], PlaybackResult, _Recorder]:
    tables = load_sequence([exported_tables / f"{WALK}.table.npz"], tulip, tulip.control_period_s)
    sim = MujocoSim(tulip)
    recorder = _Recorder(sim, tulip)
    player = Player(tulip, sim, balance=BalanceLoop.of(tulip))
    result = player.play(tables, ground_truth=sim.ground_truth, each_period=recorder)
    return tables, result, recorder


def test_measured_zmp_of_both_feet_matches_mujocos_contact_forces(
    stabilized_walk: tuple[list[JointTable], PlaybackResult, _Recorder],
) -> None:
    _, _, recorder = stabilized_walk
    error = np.linalg.norm(np.array(recorder.measured) - np.array(recorder.oracle), axis=1)
    print(
        f"ZMP from the corner sensors vs MuJoCo's contacts: {len(error)} samples, max {1e3 * error.max():.3f} mm"
    )
    assert len(error) > 1000
    assert error.max() < 1e-3


def test_attitude_estimator_tracks_mujocos_attitude_over_a_walk_with_noise(
    stabilized_walk: tuple[list[JointTable], PlaybackResult, _Recorder], tulip: Robot
) -> None:
    tables, _, recorder = stabilized_walk
    config = tulip.stabilizer
    assert config is not None
    period = tulip.control_period_s
    plan = BalancePlan.of(tables, round(RAMP_S / period), period)
    rng = np.random.default_rng(4)
    estimator = AttitudeEstimator(config.attitude_kp_rad_s, config.attitude_ki_rad_s2)
    estimator.reset(recorder.truth[0])
    errors = []
    for k, (gyro, accel, truth) in enumerate(zip(recorder.gyro, recorder.accel, recorder.truth, strict=True)):
        expected = plan.com_accel_in_world_m_s2[k]
        estimator.update(
            gyro + GYRO_BIAS_RAD_S + rng.normal(0.0, GYRO_NOISE_RAD_S, 3),
            accel + rng.normal(0.0, ACCEL_NOISE_M_S2, 3),
            period,
            (float(expected[0]), float(expected[1]), float(expected[2])),
        )
        up_estimate = _up_in_torso(estimator.quat_wxyz)
        errors.append(math.degrees(math.acos(min(1.0, float(up_estimate @ _up_in_torso(truth))))))
    rms = math.sqrt(np.mean(np.square(errors)))
    print(
        f"attitude (tilt) error over {len(errors) * period:.1f} s: {rms:.3f} deg RMS, {max(errors):.3f} max"
    )
    assert rms < 0.5


def _up_in_torso(quat_wxyz: np.ndarray) -> np.ndarray:
    w, x, y, z = quat_wxyz
    return np.array([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])


def test_stabilized_walk_does_what_its_table_says(
    stabilized_walk: tuple[list[JointTable], PlaybackResult, _Recorder],
) -> None:
    tables, result, _ = stabilized_walk
    dx, dy, _ = planned_displacement(tables)
    assert result.displacement_xy_m is not None
    print(f"{WALK} stabilized: {result.displacement_xy_m} m of ({dx}, {dy})")
    assert not result.fell and not result.safety_events and not result.balance_warnings
    assert abs(np.linalg.norm(result.displacement_xy_m) - math.hypot(dx, dy)) <= 0.02 * math.hypot(dx, dy)


class _Faulty:
    """A MuJoCo backend whose sensor readings break from `at_s` on (`corrupt` rewrites the state)."""

    def __init__(self, sim: MujocoSim, at_s: float, corrupt: dict[str, object]):
        self.sim, self.at_s, self.corrupt = sim, at_s, corrupt
        self.period_s = sim.period_s

    def _seen(self, state: RobotState) -> RobotState:
        if state.time_s < self.at_s:
            return state
        changes = {}
        for name, (index, value) in self.corrupt.items():  # type: ignore[misc]
            array = getattr(state, name).copy()
            array[index] = value
            changes[name] = array
        return replace(state, **changes)

    def reset(self, q_rad: np.ndarray) -> RobotState:
        return self._seen(self.sim.reset(q_rad))

    def step(self, command: JointCommand) -> RobotState:
        return self._seen(self.sim.step(command))

    def close(self) -> None:
        self.sim.close()


@pytest.mark.parametrize(
    ("fault", "expected"),
    [
        ({"foot_force_N": (2, math.nan)}, "left foot force sensor 2 reads nan"),
        ({"foot_force_N": (5, -20.0)}, "right foot force sensor 1 reads -20"),
        ({"foot_force_N": (0, 3000.0)}, "left foot force sensor 0 reads 3000"),  # 10x body weight
        ({"gyro_rad_s": (1, math.nan)}, "IMU gyro reads nan"),
        ({"accel_m_s2": (2, math.inf)}, "IMU accelerometer reads inf"),
    ],
)
def test_a_sensor_fault_turns_the_stabilizer_off_with_finite_commands(
    fault: dict[str, object], expected: str, exported_tables: Path, tulip: Robot
) -> None:
    tables = load_sequence([exported_tables / f"{WALK}.table.npz"], tulip, tulip.control_period_s)
    balance = BalanceLoop.of(tulip)
    backend = _Faulty(MujocoSim(tulip), RAMP_S + 1.5, fault)
    result = Player(tulip, backend, balance=balance).play(tables, duration_s=RAMP_S + 3.0)
    sent = result.log.tau_sent_Nm
    assert np.all(np.isfinite(sent)), "a non-finite command reached the actuators"
    assert balance.faulted and len(result.balance_warnings) == 1
    assert expected in result.balance_warnings[0] and "stabilizer off" in result.balance_warnings[0]
    assert not any(
        e.state in (SafetyState.NON_FINITE_COMMAND, SafetyState.CONTROLLER_ERROR)
        for e in result.safety_events
    )
    # after the fade the gains are robot.yaml's stiff ones and no correction is left
    assert balance.fade == 0.0
    assert np.array_equal(balance.kp, tulip.kp_Nm_per_rad) and np.array_equal(
        balance.kd, tulip.kd_Nms_per_rad
    )


def test_play_runs_open_loop_where_the_stabilizer_cannot_and_says_why(
    tmp_path: Path, tulip: Robot, capsys: pytest.CaptureFixture[str]
) -> None:
    from gaitlab.cli import main
    from runtime.table import encode_table
    from tests.runtime.tables import synthetic_table

    version_1 = tmp_path / "stand.table.npz"
    version_1.write_bytes(encode_table(synthetic_table(tulip, 0.3)))
    assert main(["play", str(version_1)]) == 0
    out = capsys.readouterr().out
    assert "stabilizer         off (open loop): table 'synthetic' is format version 1" in out
    assert main(["play", str(version_1), "--stabilizer"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "format version 1" in captured.err and "--no-stabilizer" in captured.err
    assert main(["play", str(version_1), "--no-stabilizer"]) == 0
    assert "stabilizer" not in capsys.readouterr().out


@pytest.mark.parametrize(("kind", "value"), [("push_swing_side", 40.0), ("delay", 6.0)])
def test_the_stabilizer_survives_a_perturbation_open_loop_does_not(
    kind: str, value: float, exported_tables: Path, tulip: Robot
) -> None:
    """Through the robustness harness (`runtime.sim.perturbations.KINDS`) and its judge: a 40 N push
    toward the swing side mid single support, or 6 ms of control delay, fells the open-loop walk and
    not the stabilized one (docs/balance.md has the thresholds of the longer walks)."""
    from gaitlab.robustness import outcome_of
    from runtime.sim.perturbation_kinds import OPEN_LOOP, PERTURBATIONS
    from runtime.sim.perturbations import KINDS

    tables = load_sequence([exported_tables / f"{WALK}.table.npz"], tulip, tulip.control_period_s)
    spec = PERTURBATIONS[kind]
    parameters = {spec.parameter: spec.si(value)}
    open_loop = outcome_of(KINDS[kind + OPEN_LOOP].play(tulip, tables, parameters, 0), tables)
    stabilized = outcome_of(KINDS[kind].play(tulip, tables, parameters, 0), tables)
    print(f"{kind} {value:g}: open loop {open_loop}, stabilized {stabilized}")
    assert not open_loop.survived
    assert stabilized.survived
