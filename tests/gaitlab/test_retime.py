"""Retiming (gaitlab.retime): faster gaits whose exported samples keep every limit.

The oracles use only what the table exports (q, q̇ at 1 kHz, α, contacts, phases) and pinocchio:
- joint torques from `pin.rnea` on the floating-base model, placed so that the loaded sole is the
  world frame at rest (base twist and acceleration from its LOCAL Jacobian: J v = 0, J a + J̇ v = 0),
  the ground's wrench at that sole eliminated from the base rows; in double support the table's α
  splits the load between the two soles (what its gravity compensation assumes). q̈ is the central
  difference of the exported q̇ within each phase: a convex combination of the motion's accelerations over ±1 ms,
  so a limit that is convex in q̈ and holds on the motion holds on it too, up to the 1 % tolerance;
- the ZMP from the full dynamics (`gaitlab.model.zmp`, itself checked against pinocchio in test_zmp.py)
  at the same (q, q̇, q̈), against the phase's support polygon.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.cli import main
from gaitlab.cli.retime import ZMP_EXCURSION_DEFAULT_M
from gaitlab.model.dynamics import InverseDynamics
from gaitlab.model.stability import margins, phase_polygons
from gaitlab.model.zmp import zmp_model
from gaitlab.phases.load import load_gait
from gaitlab.retime.constraints import ZMP_EXCURSION_M
from gaitlab.retime.gait import RetimeResult, retime_gait
from gaitlab.retime.path import phase_paths
from gaitlab.retime.phase import PathTiming
from runtime.playback import planned_displacement
from runtime.robot.model import Robot, load_robot
from runtime.robot.side import SIDES, Side
from runtime.sim.playback import play_on_mujoco
from runtime.table import JointTable, encode_table, read_table
from runtime.table_validation import load_sequence, validate_table
from tests.gaitlab.phase_files import EDGE_MARGIN, TWO_STEPS
from tests.paths import REPOSITORY

GAITS = REPOSITORY / "gaits" / "tulip"
TOLERANCE = 0.01
SHIPPED = ("walk_forward", "side_step_left")


@pytest.fixture(scope="module", params=SHIPPED)
def retimed(request: pytest.FixtureRequest) -> RetimeResult:
    result = retime_gait(load_gait(GAITS / f"{request.param}.yaml"))
    assert result.passed, result.message
    return result


class PinocchioTorque:
    """Joint torques of the robot standing on one sole, from pinocchio's RNEA (robot joint order)."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.fixed = robot.pinocchio_fixed_base
        self.fixed_data = self.fixed.createData()
        self.model = robot.pinocchio_floating_base.copy()
        columns = np.array([self.model.joints[self.model.getJointId(n)].idx_v for n in robot.joint_names])
        self.model.armature[columns] = robot.armature_kgm2
        self.data = self.model.createData()
        self.columns = columns
        self.sole = {side: self.model.getFrameId(robot.sole_frame(side)) for side in SIDES}
        self.fixed_sole = {side: self.fixed.getFrameId(robot.sole_frame(side)) for side in SIDES}

    def motion(
        self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, root: Side
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(configuration, v, a, the root sole's LOCAL Jacobian) of the floating-base model with sole
        `root` as the world frame, at rest; `data` holds this motion's kinematics afterwards."""
        model, data, robot = self.model, self.data, self.robot
        pin.framesForwardKinematics(self.fixed, self.fixed_data, robot.to_pinocchio(q))
        sole_in_base = self.fixed_data.oMf[self.fixed_sole[root]]
        state = np.concatenate([pin.SE3ToXYZQUAT(sole_in_base.inverse()), robot.to_pinocchio(q)])
        jacobian = pin.computeFrameJacobian(model, data, state, self.sole[root], pin.LOCAL)
        v, a = np.zeros(model.nv), np.zeros(model.nv)
        v[self.columns], a[self.columns] = qd, qdd
        v[:6] = -np.linalg.solve(jacobian[:, :6], jacobian[:, 6:] @ v[6:])
        pin.forwardKinematics(model, data, state, v, a)
        drift = pin.getFrameAcceleration(model, data, self.sole[root], pin.LOCAL).vector
        a[:6] = -np.linalg.solve(jacobian[:, :6], drift)
        return state, v, a, jacobian

    def joint_torques(
        self, motion: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], external: list | None = None
    ) -> np.ndarray:
        """Joint torques of `motion` (from `motion()`), the root sole's wrench eliminated from the base
        rows; `external`: pinocchio forces on the joints (LOCAL), as `pin.rnea` takes them."""
        state, v, a, jacobian = motion
        if external is None:
            tau = pin.rnea(self.model, self.data, state, v, a)
        else:
            tau = pin.rnea(self.model, self.data, state, v, a, external)
        contact = np.linalg.solve(jacobian[:, :6].T, tau[:6])
        return np.asarray((tau - jacobian.T @ contact)[self.columns])

    def __call__(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, root: Side) -> np.ndarray:
        return self.joint_torques(self.motion(q, qd, qdd, root))


def _table_motion(table: JointTable) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, q̇, q̈) of a table; q̈ by central differences of q̇ within each phase (one-sided at its
    ends, so that no sample mixes the accelerations of two phases with different supports)."""
    q, qd = table.arrays["q_desired_rad"], table.arrays["qd_desired_rad_s"]
    qdd = np.empty_like(qd)
    edges = np.flatnonzero(np.diff(table.arrays["phase_index"]) != 0) + 1
    for rows in np.split(np.arange(len(qd)), edges):
        qdd[rows] = np.gradient(qd[rows], 1.0 / table.rate_hz, axis=0) if len(rows) > 1 else 0.0
    return q, qd, qdd


def _pinocchio_torques(robot: Robot, table: JointTable) -> np.ndarray:
    """(n, nq) torque of every exported sample: stance sole in single support, α split in double."""
    q, qd, qdd = _table_motion(table)
    arrays = table.arrays
    torque = PinocchioTorque(robot)
    out = np.empty_like(q)
    for k in range(len(q)):
        stance: Side = "left" if arrays["stance_is_left"][k] else "right"
        on_stance = torque(q[k], qd[k], qdd[k], stance)
        if arrays["contact_left"][k] and arrays["contact_right"][k]:
            other: Side = "right" if stance == "left" else "left"
            on_left = 1.0 - float(arrays["alpha"][k])  # α = 1 with the CoM over the right foot
            share = on_left if stance == "left" else 1.0 - on_left
            on_stance = share * on_stance + (1 - share) * torque(q[k], qd[k], qdd[k], other)
        out[k] = on_stance
    return out


def test_inverse_dynamics_matches_pinocchio(tulip: Robot) -> None:
    """The symbolic Newton–Euler rooted at either sole (plus armature) against pinocchio, to 1e-9."""
    rng = np.random.default_rng(5)
    dynamics = InverseDynamics(zmp_model(tulip))
    legs = dynamics.legs
    leg_columns = np.array([tulip.joint_index(name) for name in legs.leg_joint_names])
    n = 12
    q = rng.uniform(tulip.limits.lower_rad, tulip.limits.upper_rad, (n, tulip.nq))
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    qd[:, leg_columns] = rng.normal(0.0, 1.0, (n, 12))
    qdd[:, leg_columns] = rng.normal(0.0, 4.0, (n, 12))
    reference = PinocchioTorque(tulip)
    for side in SIDES:
        mine = dynamics.torque(q, qd, qdd, np.full(n, side == "left"))
        expected = np.array([reference(q[k], qd[k], qdd[k], side) for k in range(n)])
        np.testing.assert_allclose(mine, expected, rtol=0, atol=1e-9 * max(1.0, np.abs(expected).max()))
        # at rest: the gravity torques G_j of gaitlab.model.kinematics (∂V/∂q on sole j)
        still = dynamics.torque(q, np.zeros_like(q), np.zeros_like(q), np.full(n, side == "left"))
        q_leg, q_other = legs.split(q)
        gravity_leg, gravity_other = legs.rooted_at(side).gravity_function(q_leg[0], q_other[0])
        gravity = legs.join(np.asarray(gravity_leg).ravel(), np.asarray(gravity_other).ravel())
        np.testing.assert_allclose(still[0], gravity, rtol=0, atol=1e-9 * np.abs(gravity).max())


def _assert_kept_phases_have_the_designed_samples(retimed: RetimeResult, designed: GaitAnalysis) -> None:
    """The oracle: the gait analysed as designed (what `gaitlab export` writes), row for row at the
    same time within each phase kept at its designed timing."""
    table = retimed.table
    assert table is not None
    retimed_starts = [p["start_s"] for p in table.metadata["phases"]]
    designed_starts = np.r_[0.0, np.cumsum(table.metadata["retimed_from"]["phase_durations_s"])[:-1]]
    for k in [k for k, p in enumerate(retimed.phases) if p.kept]:
        rows = np.flatnonzero(table.arrays["phase_index"] == k)
        local = table.arrays["time_s"][rows] - retimed_starts[k]
        same = np.round((local + designed_starts[k]) * table.rate_hz).astype(int)
        np.testing.assert_allclose(table.arrays["q_desired_rad"][rows], designed.ik.q_rad[same], atol=1e-12)
        np.testing.assert_allclose(
            table.arrays["qd_desired_rad_s"][rows], designed.ik.qd_rad_s[same], atol=1e-12
        )


def _retimed_rows(retimed: RetimeResult) -> np.ndarray:
    """(n,) the table's rows in phases that were retimed (not kept at their designed timing)."""
    assert retimed.table is not None
    kept = np.array([bool(p.kept) for p in retimed.phases])
    return ~kept[retimed.table.arrays["phase_index"]]


def test_retimed_gait_is_faster(retimed: RetimeResult) -> None:
    """Faster overall; a phase that cannot be retimed faster within the limits keeps its designed
    timing and says why, unless that timing breaks a limit the retiming enforces for playback (speed,
    acceleration, torque, |ZMP − CoM| on the original samples): then it is slower than designed."""
    assert retimed.retimed_duration_s < 0.75 * retimed.original_duration_s
    gait = load_gait(GAITS / f"{retimed.gait}.yaml")
    original = analyser_for(gait).analyse(gait)
    index = original.trajectory.phase_index
    excursion = np.abs(original.position_zmp_in_stance_m - original.position_com_in_stance_m[:, :2]).max(
        axis=1
    )
    for k, phase in enumerate(retimed.phases):
        if phase.kept:
            assert phase.limiting == "designed" and phase.retimed_duration_s == phase.original_duration_s
            assert excursion[index == k].max() <= retimed.zmp_excursion_m
            continue
        assert phase.hold or phase.limiting in ("velocity", "acceleration", "torque", "zmp", "excursion")
        if phase.retimed_duration_s > phase.original_duration_s + 1e-9:
            assert excursion[index == k].max() > retimed.zmp_excursion_m, (
                f"{phase.name}: slower than designed although the design keeps the playback limits"
            )
    table = retimed.table
    assert table is not None
    metadata = table.metadata
    assert metadata["retimed_from"]["duration_s"] == pytest.approx(retimed.original_duration_s)
    assert metadata["retimed_from"]["kept_designed_timing"] == [p.kept or None for p in retimed.phases]
    assert metadata["duration_s"] == pytest.approx(retimed.retimed_duration_s)
    assert metadata["checks"]["passed"] is True
    assert len(table) == round(retimed.retimed_duration_s * table.rate_hz) + 1


def test_exported_samples_keep_speed_and_position_limits(retimed: RetimeResult, tulip: Robot) -> None:
    assert retimed.table is not None
    q, qd, _ = _table_motion(retimed.table)
    assert np.all(np.abs(qd) <= (1 + TOLERANCE) * tulip.limits.velocity_rad_s)
    assert np.all(q >= tulip.limits.lower_rad) and np.all(q <= tulip.limits.upper_rad)
    # q̇ is the derivative of q: the trapezoid rule over each 1 ms step
    step = np.diff(q, axis=0) - 0.5 * (qd[1:] + qd[:-1]) / retimed.table.rate_hz
    assert np.abs(step).max() < 1e-5


def test_exported_samples_keep_torque_limits(retimed: RetimeResult, tulip: Robot) -> None:
    """Within the gait's torque reserve (`max_torque_fraction`) of the motor limits, by pinocchio."""
    assert retimed.table is not None
    torque = _pinocchio_torques(tulip, retimed.table)
    qd = retimed.table.arrays["qd_desired_rad_s"]
    reserve = load_gait(GAITS / f"{retimed.gait}.yaml").max_torque_fraction
    limit = (1 + TOLERANCE) * reserve * tulip.limits.torque_Nm
    assert np.all(np.abs(torque) <= limit), (np.abs(torque) / tulip.limits.torque_Nm).max()
    with_friction = np.abs(torque + tulip.damping_Nms_per_rad * qd) + tulip.friction_Nm
    assert np.all(with_friction <= limit), (with_friction / tulip.limits.torque_Nm).max()


def test_exported_samples_keep_the_zmp_margin(retimed: RetimeResult, tulip: Robot) -> None:
    table = retimed.table
    assert table is not None
    q, qd, qdd = _table_motion(table)
    arrays = table.arrays
    zmp = zmp_model(tulip).zmp_in_stance(q, qd, qdd, arrays["stance_is_left"])
    assert not np.isnan(zmp).any(), "the foot would lift off"
    polygons = phase_polygons(load_gait(GAITS / f"{retimed.gait}.yaml"), tulip)
    margin = margins(zmp, arrays["phase_index"], polygons).margin_m
    retimed_rows = _retimed_rows(retimed)
    assert margin[retimed_rows].min() >= (1 - TOLERANCE) * retimed.required_zmp_margin_m, margin.min()
    assert margin.min() >= 0.0  # the designed phases keep what `gaitlab check` requires of them
    # the table's column is the same ZMP at the exact q̈ (which jumps where the bang-bang s̈ switches)
    assert np.median(np.abs(arrays["zmp_margin_m"] - margin)) < 1e-5


def test_the_retime_keeps_the_zmp_margin_the_robot_asks() -> None:
    """Kestrel asks 20 mm of ZMP margin of every sample (`required_zmp_margin_m`, what `gaitlab check`
    judges), more than its gaits' 10 mm static margin. At 25 mm of excursion toppra kept only the
    10 mm and the retimed kick's samples came to 17.5 mm: the check refused the table. The ZMP is
    recomputed from the table's motion, as above."""
    gait = load_gait(REPOSITORY / "gaits" / "kestrel" / "kick_left.yaml")
    robot = load_robot("kestrel")
    assert robot.required_zmp_margin_m > gait.required_static_margin_m
    retimed = retime_gait(gait, zmp_excursion_m=0.025)
    assert retimed.table is not None, retimed.message
    assert retimed.required_zmp_margin_m == robot.required_zmp_margin_m
    q, qd, qdd = _table_motion(retimed.table)
    arrays = retimed.table.arrays
    zmp = zmp_model(robot).zmp_in_stance(q, qd, qdd, arrays["stance_is_left"])
    margin = margins(zmp, arrays["phase_index"], phase_polygons(gait, robot)).margin_m
    assert margin[_retimed_rows(retimed)].min() >= (1 - TOLERANCE) * robot.required_zmp_margin_m, margin.min()


def test_exported_samples_keep_the_zmp_near_the_com(retimed: RetimeResult, tulip: Robot) -> None:
    """|ZMP − CoM| per axis, the ZMP recomputed from the table's motion, the CoM the table's own."""
    table = retimed.table
    assert table is not None
    q, qd, qdd = _table_motion(table)
    arrays = table.arrays
    zmp = zmp_model(tulip).zmp_in_stance(q, qd, qdd, arrays["stance_is_left"])
    stance_to_world = np.where(
        arrays["stance_is_left"][:, None, None],
        arrays["transform_left_sole_to_world"],
        arrays["transform_right_sole_to_world"],
    )
    zmp_in_world = np.einsum("nij,nj->ni", stance_to_world[:, :2, :2], zmp) + stance_to_world[:, :2, 3]
    excursion = np.abs(zmp_in_world - arrays["position_com_in_world_m"][:, :2])
    limit = retimed.zmp_excursion_m
    # at the s̈ switches the differenced q̈ smears a jump: judge those by the exact q̈ of the result
    assert np.percentile(excursion.max(axis=1), 99) <= (1 + TOLERANCE) * limit
    assert retimed.limits is not None
    assert retimed.limits.zmp_excursion_m.max() <= (1 + TOLERANCE) * limit


def test_phase_boundaries_are_at_rest(retimed: RetimeResult) -> None:
    table = retimed.table
    assert table is not None
    starts = [p["start_s"] for p in table.metadata["phases"]] + [table.metadata["duration_s"]]
    rows = np.round(np.array(starts) * table.rate_hz).astype(int)
    rows = np.minimum(rows, len(table) - 1)
    rows = rows[_retimed_rows(retimed)[rows]]  # a designed phase's boundary is the CLIK's (~1e-4 rad/s)
    assert len(rows) and np.abs(table.arrays["qd_desired_rad_s"][rows]).max() <= 1e-9


def test_table_is_valid_for_the_runtime(retimed: RetimeResult, tulip: Robot, tmp_path: Path) -> None:
    assert retimed.table is not None
    path = tmp_path / "retimed.table.npz"
    path.write_bytes(encode_table(retimed.table))
    table = read_table(path)
    validate_table(table, tulip, path, 1.0 / table.rate_hz)
    assert table.metadata["gait"].endswith("_retimed")


def test_path_timing_is_toppras_constant_acceleration_parametrization() -> None:
    """`PathTiming` evaluates toppra's own ParametrizeConstAccel (vectorised)."""
    import toppra

    gait = load_gait(GAITS / "kick_left.yaml")
    analysis = analyser_for(gait).analyse(gait)
    path = next(p for p in phase_paths(analysis) if not p.hold)
    rng = np.random.default_rng(3)
    sd = np.r_[0.0, rng.uniform(0.5, 2.0, len(path.s_grid) - 2), 0.0]
    timing = PathTiming.of(path.s_grid, sd)
    reference = toppra.parametrizer.ParametrizeConstAccel(path.spline, path.s_grid, sd)
    assert timing.duration_s == pytest.approx(reference.duration, rel=1e-12)
    t = np.linspace(0.0, timing.duration_s, 357)
    s, sd_t, sdd_t = timing(t)
    np.testing.assert_allclose(path.spline(s), reference(t), atol=1e-10)
    np.testing.assert_allclose(path.spline(s, 1) * sd_t[:, None], reference(t, 1), atol=1e-9)
    expected = path.spline(s, 2) * (sd_t**2)[:, None] + path.spline(s, 1) * sdd_t[:, None]
    np.testing.assert_allclose(expected, reference(t, 2), atol=1e-7)


def test_a_hold_keeps_its_duration() -> None:
    result = retime_gait(load_gait(GAITS / "stand.yaml"))
    assert result.passed
    assert result.retimed_duration_s == pytest.approx(3.0)
    assert all(p.hold and p.limiting == "hold" for p in result.phases)


def _retime(paths: list[Path], out: Path, *options: str) -> int:
    return main(["retime", *map(str, paths), "--out", str(out), *options])


def test_the_command_default_is_the_library_default() -> None:
    assert ZMP_EXCURSION_DEFAULT_M == ZMP_EXCURSION_M


def test_command_writes_a_checked_table(
    tmp_path: Path, tulip: Robot, capsys: pytest.CaptureFixture[str]
) -> None:
    source = tmp_path / "two_steps.yaml"
    source.write_text(TWO_STEPS)
    out = tmp_path / "tables"
    assert _retime([source], out) == 0
    written = out / "two_steps_retimed.table.npz"
    table = read_table(written)
    validate_table(table, tulip, written, 1e-3)
    metadata = table.metadata
    assert metadata["retimed_from"]["gait"] == "two_steps"
    assert metadata["retimed_from"]["duration_s"] == pytest.approx(load_gait(source).duration_s)
    assert metadata["duration_s"] < metadata["retimed_from"]["duration_s"]
    report = capsys.readouterr().out
    assert "two_steps" in report and "faster" in report and "limited by" in report
    json.dumps(metadata)


def test_retimed_table_walks_in_mujoco(tmp_path: Path, tulip: Robot) -> None:
    """docs/design.md: a gait works when its table, played with PD + gravity compensation, moves the
    robot as planned without falling."""
    source = tmp_path / "two_steps.yaml"
    source.write_text(TWO_STEPS)
    result = retime_gait(load_gait(source))
    assert result.table is not None, result.message
    written = tmp_path / "two_steps_retimed.table.npz"
    written.write_bytes(encode_table(result.table))
    tables = load_sequence([written], tulip, tulip.control_period_s)
    played = play_on_mujoco(tulip, tables)
    dx, dy, _ = planned_displacement(tables)
    assert not played.fell and not played.safety_events
    assert played.displacement_xy_m is not None
    assert np.linalg.norm(played.displacement_xy_m - [dx, dy]) <= 0.15 * np.hypot(dx, dy)


def test_a_gait_at_its_margin_retimes_no_slower_than_designed(tmp_path: Path, tulip: Robot) -> None:
    """The issue's case: a 4-step walk whose worst static margin is exactly the required 10 mm was
    refused for every swing phase (the tightening loop asked for a 10.5 mm ZMP margin, more than the
    phase has at rest). It passes `gaitlab check`, so it retimes: the swings, which no timing within
    the limits makes faster (at rest the ZMP is on the 10 mm line), keep their designed timing and
    say why. (It falls in MuJoCo, as designed too: 10 mm is no margin for PD tracking errors.)"""
    source = tmp_path / "edge_margin.yaml"
    source.write_text(EDGE_MARGIN)
    gait = load_gait(source)
    designed = analyser_for(gait).analyse(gait)
    assert designed.static_margin.margin_m.min() == pytest.approx(gait.required_static_margin_m, abs=1e-9)
    assert main(["check", str(source), "--no-progress"]) == 0
    result = retime_gait(gait)
    assert result.passed, result.message
    assert result.retimed_duration_s <= result.original_duration_s
    swings = [p for p in result.phases if p.kind == "single_support"]
    assert swings and all(p.kept and p.retimed_duration_s == p.original_duration_s for p in swings)
    assert all("not faster than designed" in p.kept or "at rest" in p.kept for p in swings)
    assert all(p.zmp_margin_m <= gait.required_static_margin_m + 1e-6 for p in result.phases)
    assert any(not p.kept and p.speedup > 1.0 for p in result.phases)  # the others are retimed faster
    assert result.table is not None
    _assert_kept_phases_have_the_designed_samples(result, designed)
    written = tmp_path / "edge_margin_retimed.table.npz"
    written.write_bytes(encode_table(result.table))
    load_sequence([written], tulip, tulip.control_period_s)


def test_command_refuses_an_impossible_margin(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A ZMP margin the gait cannot keep even standing still: exit 1, no table, and why."""
    source = tmp_path / "two_steps.yaml"
    source.write_text(TWO_STEPS)
    out = tmp_path / "tables"
    assert _retime([source], out, "--zmp-margin", "0.2") == 1
    assert not list(out.glob("*.npz")) if out.exists() else True
    assert "broken even at rest by the zmp constraint" in capsys.readouterr().err


def test_command_bad_input(tmp_path: Path) -> None:
    assert _retime([tmp_path / "missing.yaml"], tmp_path) == 2
    source = tmp_path / "two_steps.yaml"
    source.write_text(TWO_STEPS)
    assert _retime([source], tmp_path, "--zmp-margin", "-0.01") == 2
    broken = tmp_path / "broken.yaml"
    broken.write_text("robot: tulip\nwalk: {steps: two}\n")
    assert _retime([broken], tmp_path) == 2


def test_two_gaits_of_one_name_do_not_overwrite_each_other(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    tulip, kestrel = GAITS / "stand.yaml", GAITS.parent / "kestrel" / "stand.yaml"
    assert _retime([tulip], tmp_path) == 0
    alone = (tmp_path / "stand_retimed.table.npz").read_bytes()
    assert _retime([tulip, kestrel], tmp_path) == 2
    err = capsys.readouterr().err
    assert f"{kestrel}: its table {tmp_path / 'stand_retimed.table.npz'} was already written" in err
    assert (tmp_path / "stand_retimed.table.npz").read_bytes() == alone


def test_the_retime_keeps_the_gaits_torque_reserve(tmp_path: Path, tulip: Robot) -> None:
    """With `max_torque_fraction` the retimed samples stay within that share of the motor limits (by
    pinocchio, friction in), set just below what the same gait retimed without it reaches."""

    def peak_ratio(name: str, text: str) -> float:
        path = tmp_path / f"{name}.yaml"
        path.write_text(text)
        result = retime_gait(load_gait(path))
        assert result.passed and result.table is not None, result.message
        torque = _pinocchio_torques(tulip, result.table)
        qd = result.table.arrays["qd_desired_rad_s"]
        with_friction = np.abs(torque + tulip.damping_Nms_per_rad * qd) + tulip.friction_Nm
        return float((with_friction / tulip.limits.torque_Nm).max())

    free = peak_ratio("free", TWO_STEPS)
    reserve = free - 0.01
    reserved = TWO_STEPS.replace("robot: tulip\n", f"robot: tulip\nmax_torque_fraction: {reserve:.4f}\n")
    assert peak_ratio("reserved", reserved) <= (1 + 1e-3) * reserve < free
