"""Symbolic leg kinematics (gaitlab.model.kinematics) against pinocchio numerics and finite differences.

Oracles, all on random configurations within the joint limits:
- placements, task vector, corners: `pin.framesForwardKinematics` on the fixed-base model, relative
  transforms inv(oMf[stance sole]) · oMf[frame]; RPY by `pin.rpy.matrixToRpy`.
- whole-body CoM: the floating-base model at an identity base (the fixed-base model's
  `centerOfMass` leaves out the torso, merged into the universe).
- Jacobian: (a) the floating-base model placed with the stance sole at the world, the base motion
  eliminated by holding the stance sole still; (b) fixed-base frame Jacobians with the stance
  sole's motion subtracted; (c) central finite differences of the CasADi task function.
- gravity: `computeGeneralizedGravity` on the floating base with the stance sole at the world,
  the base rows balanced by the support wrench at the stance sole.
"""

from __future__ import annotations

import re
from pathlib import Path

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from gaitlab.model.kinematics import KinematicsError, LegKinematics, evaluate_batch, leg_kinematics
from gaitlab.model.rotations import rpy_of_rotation
from runtime.robot.model import Robot, load_robot
from runtime.robot.side import SIDES, Side

N_CONFIGURATIONS = 25
EXACT = 1e-9
FINITE_DIFFERENCE = 1e-6


def _configurations(robot: Robot, seed: int, n: int = N_CONFIGURATIONS) -> np.ndarray:
    """Robot-order joint vectors (n, nq), uniform within the joint limits, the standing posture first."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.limits.lower_rad, robot.limits.upper_rad, (n, robot.nq))
    q[0] = robot.q_standing_rad
    return q


def _other(side: Side) -> Side:
    return "right" if side == "left" else "left"


def _fixed_placements(robot: Robot, q_robot: np.ndarray, stance: Side) -> dict[str, pin.SE3]:
    """Placements in the stance sole frame of the torso, the swing sole (fixed-base pinocchio)."""
    model = robot.pinocchio_fixed_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, robot.to_pinocchio(q_robot))
    stance_in_base = data.oMf[model.getFrameId(robot.sole_frame(stance))]
    return {
        "torso": stance_in_base.actInv(data.oMf[model.getFrameId(robot.base_link)]),
        "swing": stance_in_base.actInv(data.oMf[model.getFrameId(robot.sole_frame(_other(stance)))]),
        "stance_in_base": stance_in_base,
    }


def _floating_q(robot: Robot, q_robot: np.ndarray, base_in_world: pin.SE3) -> np.ndarray:
    """Floating-base configuration [xyz, quat xyzw, joints in pinocchio order]."""
    return np.concatenate([pin.SE3ToXYZQUAT(base_in_world), robot.to_pinocchio(q_robot)])


def _floating_velocity_index(robot: Robot) -> np.ndarray:
    """Column of each robot joint (robot order) in a floating-base Jacobian."""
    model = robot.pinocchio_floating_base
    return np.array([model.joints[model.getJointId(name)].idx_v for name in robot.joint_names])


def _fixed_velocity_index(robot: Robot) -> np.ndarray:
    model = robot.pinocchio_fixed_base
    return np.array([model.joints[model.getJointId(name)].idx_v for name in robot.joint_names])


def _com_in_stance(robot: Robot, q_robot: np.ndarray, stance: Side) -> np.ndarray:
    model = robot.pinocchio_floating_base
    com_in_base = pin.centerOfMass(model, model.createData(), _floating_q(robot, q_robot, pin.SE3.Identity()))
    return _fixed_placements(robot, q_robot, stance)["stance_in_base"].actInv(com_in_base)


def _stance_rooted_jacobian_floating(robot: Robot, q_robot: np.ndarray, stance: Side) -> np.ndarray:
    """12×12 task Jacobian from the floating base with the stance sole held at the world frame."""
    model = robot.pinocchio_floating_base
    data = model.createData()
    stance_in_base = _fixed_placements(robot, q_robot, stance)["stance_in_base"]
    q = _floating_q(robot, q_robot, stance_in_base.inverse())
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    np.testing.assert_allclose(
        data.oMf[model.getFrameId(robot.sole_frame(stance))].homogeneous, np.eye(4), atol=1e-12
    )

    def frame_jacobian(frame: str) -> np.ndarray:
        return pin.getFrameJacobian(model, data, model.getFrameId(frame), pin.LOCAL_WORLD_ALIGNED)

    j_stance = frame_jacobian(robot.sole_frame(stance))
    j_swing = frame_jacobian(robot.sole_frame(_other(stance)))
    j_torso = frame_jacobian(robot.base_link)
    j_com = pin.jacobianCenterOfMass(model, data, q)
    full = np.vstack([j_com, j_swing[:3], j_torso[3:], j_swing[3:]])
    # Holding the stance sole still: J_S,base v_base + J_S,joints q̇ = 0.
    base_velocity_per_joint = -np.linalg.solve(j_stance[:, :6], j_stance[:, 6:])
    constrained = full[:, 6:] + full[:, :6] @ base_velocity_per_joint
    return constrained[:, _floating_velocity_index(robot)[:12] - 6]


def _stance_rooted_frame_jacobian_fixed(robot: Robot, q_robot: np.ndarray, stance: Side) -> np.ndarray:
    """Rows 3:12 (swing position, torso and swing angular velocity) from fixed-base frame Jacobians."""
    model = robot.pinocchio_fixed_base
    data = model.createData()
    q = robot.to_pinocchio(q_robot)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    ids = {name: model.getFrameId(name) for name in (robot.sole_frame("left"), robot.sole_frame("right"))}
    ids["torso"] = model.getFrameId(robot.base_link)
    stance_id, swing_id = ids[robot.sole_frame(stance)], ids[robot.sole_frame(_other(stance))]

    def jac(frame_id: int) -> np.ndarray:
        return pin.getFrameJacobian(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)

    j_stance, j_swing, j_torso = jac(stance_id), jac(swing_id), jac(ids["torso"])
    rotation_t = data.oMf[stance_id].rotation.T
    lever = data.oMf[swing_id].translation - data.oMf[stance_id].translation
    # d/dt R_Sᵀ(p − p_S) = R_Sᵀ(ṗ − ṗ_S − ω_S × (p − p_S)); ω relative = R_Sᵀ(ω_X − ω_S).
    swing_linear = rotation_t @ (j_swing[:3] - j_stance[:3] + pin.skew(lever) @ j_stance[3:])
    torso_angular = rotation_t @ (j_torso[3:] - j_stance[3:])
    swing_angular = rotation_t @ (j_swing[3:] - j_stance[3:])
    rows = np.vstack([swing_linear, torso_angular, swing_angular])
    return rows[:, _fixed_velocity_index(robot)[:12]]


def _gravity_from_support_wrench(robot: Robot, q_robot: np.ndarray, stance: Side) -> np.ndarray:
    """Holding torques (robot order) with the stance sole at the world, from the floating base."""
    model = robot.pinocchio_floating_base
    data = model.createData()
    stance_in_base = _fixed_placements(robot, q_robot, stance)["stance_in_base"]
    q = _floating_q(robot, q_robot, stance_in_base.inverse())
    g = pin.computeGeneralizedGravity(model, data, q)
    j_stance = pin.computeFrameJacobian(model, data, q, model.getFrameId(robot.sole_frame(stance)), pin.LOCAL)
    wrench = np.linalg.solve(j_stance[:, :6].T, g[:6])
    tau = g[6:] - j_stance[:, 6:].T @ wrench
    return tau[_floating_velocity_index(robot) - 6]


def _evaluate(robot: Robot, stance: Side, q_robot: np.ndarray) -> dict[str, np.ndarray]:
    """Every output of every function of the stance model at one configuration, as numpy."""
    kinematics = leg_kinematics(robot)
    rooted = kinematics.rooted_at(stance)
    q_leg, q_other = kinematics.split(q_robot)
    out: dict[str, np.ndarray] = {}
    for function in (
        rooted.task_and_jacobian_function,
        rooted.com_function,
        rooted.corners_function,
        rooted.placements_function,
        rooted.gravity_function,
    ):
        values = function.call({"q_leg": q_leg, "q_other": q_other})
        out.update({name: np.asarray(ca.densify(value).full()) for name, value in values.items()})
    return out


# ---- the shipped robot ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def kinematics(tulip: Robot) -> LegKinematics:
    return leg_kinematics(tulip)


def _check_against_pinocchio(robot: Robot, stance: Side, configurations: np.ndarray) -> dict[str, float]:
    """Compare everything to the pinocchio oracles; returns the largest error per quantity."""
    errors = dict.fromkeys(("task", "placements", "com", "corners", "jacobian", "gravity"), 0.0)
    for q in configurations:
        got = _evaluate(robot, stance, q)
        frames = _fixed_placements(robot, q, stance)
        com = _com_in_stance(robot, q, stance)
        swing, torso = frames["swing"], frames["torso"]
        task = np.concatenate(
            [com, swing.translation, pin.rpy.matrixToRpy(torso.rotation), pin.rpy.matrixToRpy(swing.rotation)]
        )
        corners_swing = robot.contact_corners_in_sole_m(_other(stance)) @ swing.rotation.T + swing.translation
        jacobian = _stance_rooted_jacobian_floating(robot, q, stance)
        np.testing.assert_allclose(
            _stance_rooted_frame_jacobian_fixed(robot, q, stance), jacobian[3:], atol=EXACT
        )
        comparisons = {
            "task": [(got["task_in_stance"][:, 0], task)],
            "placements": [
                (got["position_torso_in_stance"][:, 0], torso.translation),
                (got["rotation_torso_to_stance"], torso.rotation),
                (got["position_swing_in_stance"][:, 0], swing.translation),
                (got["rotation_swing_to_stance"], swing.rotation),
            ],
            "com": [(got["position_com_in_stance"][:, 0], com)],
            "corners": [
                (got["corners_stance_in_stance"], robot.contact_corners_in_sole_m(stance)),
                (got["corners_swing_in_stance"], corners_swing),
            ],
            "jacobian": [(got["jacobian_task_in_stance"], jacobian)],
            "gravity": [
                (
                    np.concatenate([got["torque_gravity_leg"][:, 0], got["torque_gravity_other"][:, 0]]),
                    np.concatenate(
                        leg_kinematics(robot).split(_gravity_from_support_wrench(robot, q, stance))
                    ),
                )
            ],
        }
        for name, pairs in comparisons.items():
            for actual, expected in pairs:
                np.testing.assert_allclose(actual, expected, atol=EXACT, rtol=0, err_msg=f"{name}, q = {q}")
                errors[name] = max(errors[name], float(np.max(np.abs(actual - expected))))
    return errors


@pytest.mark.parametrize("stance", SIDES)
def test_everything_matches_pinocchio(tulip: Robot, stance: Side) -> None:
    errors = _check_against_pinocchio(
        tulip, stance, _configurations(tulip, seed=1 if stance == "left" else 2)
    )
    print(f"max errors vs pinocchio, stance {stance}: {errors}")


@pytest.mark.parametrize("stance", SIDES)
def test_jacobian_matches_finite_differences(kinematics: LegKinematics, tulip: Robot, stance: Side) -> None:
    rooted = kinematics.rooted_at(stance)
    step = 1e-6
    for q in _configurations(tulip, seed=3, n=20):
        q_leg, q_other = kinematics.split(q)
        jacobian = np.asarray(rooted.jacobian_function(q_leg, q_other))
        numeric = np.zeros((12, 12))
        for k in range(12):
            delta = np.zeros(12)
            delta[k] = step
            x_plus, torso_plus, swing_plus = (
                np.asarray(v) for v in rooted.task_function(q_leg + delta, q_other)
            )
            x_minus, torso_minus, swing_minus = (
                np.asarray(v) for v in rooted.task_function(q_leg - delta, q_other)
            )
            numeric[:6, k] = (x_plus[:6, 0] - x_minus[:6, 0]) / (2 * step)
            numeric[6:9, k] = pin.log3(torso_plus @ torso_minus.T) / (2 * step)
            numeric[9:, k] = pin.log3(swing_plus @ swing_minus.T) / (2 * step)
        np.testing.assert_allclose(jacobian, numeric, atol=FINITE_DIFFERENCE, rtol=0)


@pytest.mark.parametrize("stance", SIDES)
def test_jacobian_equals_casadi_differentiation_of_the_task(kinematics: LegKinematics, stance: Side) -> None:
    """The hand-built geometric Jacobian equals ∂x/∂q (positions) and vee(∂R/∂q Rᵀ) (rotations)."""
    rooted = kinematics.rooted_at(stance)
    q = kinematics.q_leg
    rows = [ca.jacobian(rooted.position_com_in_stance, q), ca.jacobian(rooted.position_swing_in_stance, q)]
    for rotation in (rooted.rotation_torso_to_stance, rooted.rotation_swing_to_stance):
        columns = []
        for k in range(12):
            spin = ca.mtimes(ca.jacobian(ca.vec(rotation), q[k]).reshape((3, 3)), rotation.T)
            columns.append(ca.vertcat(spin[2, 1], spin[0, 2], spin[1, 0]))
        rows.append(ca.horzcat(*columns))
    reference = ca.Function("reference", kinematics.inputs, [ca.vertcat(*rows)])
    for sample in _configurations(kinematics.robot, seed=4, n=20):
        q_leg, q_other = kinematics.split(sample)
        np.testing.assert_allclose(
            np.asarray(rooted.jacobian_function(q_leg, q_other)),
            np.asarray(reference(q_leg, q_other)),
            atol=1e-12,
        )


def test_rpy_of_rotation_matches_pinocchio() -> None:
    rotation = ca.SX.sym("R", 3, 3)
    function = ca.Function("rpy", [rotation], [rpy_of_rotation(rotation)])
    rng = np.random.default_rng(5)
    for _ in range(50):
        rpy = rng.uniform([-np.pi, -np.pi / 2 + 1e-3, -np.pi], [np.pi, np.pi / 2 - 1e-3, np.pi])
        matrix = pin.rpy.rpyToMatrix(rpy)
        np.testing.assert_allclose(
            np.asarray(function(matrix))[:, 0], pin.rpy.matrixToRpy(matrix), atol=1e-12
        )
        np.testing.assert_allclose(np.asarray(function(matrix))[:, 0], rpy, atol=1e-9)


def test_gravity_in_double_stance_posture_is_symmetric(kinematics: LegKinematics, tulip: Robot) -> None:
    """Mirror check on the standing posture: G_R on the right leg mirrors G_L on the left leg."""
    q_leg, q_other = kinematics.split(tulip.q_standing_rad)
    right = np.asarray(kinematics.right.gravity_function(q_leg, q_other)[0])[:, 0]
    left = np.asarray(kinematics.left.gravity_function(q_leg, q_other)[0])[:, 0]
    mirror = np.array([-1, -1, 1, 1, 1, -1])  # yaw and roll flip sign in a left-right mirror
    np.testing.assert_allclose(right[6:], mirror * left[:6], atol=1e-12)
    np.testing.assert_allclose(right[:6], mirror * left[6:], atol=1e-12)
    assert np.max(np.abs(right[6:])) > 1.0  # the stance leg carries the robot


@pytest.mark.parametrize("stance", SIDES)
def test_batched_evaluation_matches_per_sample_calls(
    kinematics: LegKinematics, tulip: Robot, stance: Side
) -> None:
    rooted = kinematics.rooted_at(stance)
    q_leg, q_other = kinematics.split(_configurations(tulip, seed=6, n=30))
    for function in (rooted.task_and_jacobian_function, rooted.corners_function, rooted.gravity_function):
        batched = evaluate_batch(function, q_leg, q_other)
        shared_other = evaluate_batch(function, q_leg, q_other[0])
        assert len(batched) == function.n_out()
        for i, output in enumerate(batched):
            rows, cols = function.size1_out(i), function.size2_out(i)
            assert output.shape == ((30, rows) if cols == 1 else (30, rows, cols))
        for n in range(30):
            single = function(q_leg[n], q_other[n])
            single = single if isinstance(single, tuple) else (single,)
            single_shared = function(q_leg[n], q_other[0])
            single_shared = single_shared if isinstance(single_shared, tuple) else (single_shared,)
            for i in range(function.n_out()):
                expected = ca.densify(single[i]).full()
                np.testing.assert_array_equal(
                    batched[i][n], expected[:, 0] if expected.shape[1] == 1 else expected
                )
                expected_shared = ca.densify(single_shared[i]).full()
                np.testing.assert_array_equal(
                    shared_other[i][n],
                    expected_shared[:, 0] if expected_shared.shape[1] == 1 else expected_shared,
                )


def test_batched_evaluation_rejects_bad_shapes(kinematics: LegKinematics) -> None:
    function = kinematics.right.task_function
    with pytest.raises(ValueError, match="inputs"):
        evaluate_batch(function, np.zeros((3, 12)))
    with pytest.raises(ValueError, match="q_leg"):
        evaluate_batch(function, np.zeros((3, 11)), np.zeros(kinematics.n_other))
    with pytest.raises(ValueError, match="common N"):
        evaluate_batch(function, np.zeros((3, 12)), np.zeros((4, kinematics.n_other)))
    empty = evaluate_batch(function, np.zeros((0, 12)), np.zeros(kinematics.n_other))
    assert [e.shape for e in empty] == [(0, 12), (0, 3, 3), (0, 3, 3)]


def test_built_once_per_robot(kinematics: LegKinematics, tulip: Robot) -> None:
    assert leg_kinematics(tulip) is kinematics
    assert kinematics.rooted_at("right") is kinematics.right
    assert kinematics.right.task_function is kinematics.right.task_function
    assert kinematics.right.task_function.name() != kinematics.left.task_function.name()
    with pytest.raises(KinematicsError, match="stance"):
        kinematics.rooted_at("middle")  # type: ignore[arg-type]


def test_split_and_join_are_inverse(kinematics: LegKinematics, tulip: Robot) -> None:
    q = _configurations(tulip, seed=7, n=5)
    q_leg, q_other = kinematics.split(q)
    assert q_leg.shape == (5, 12)
    assert q_other.shape == (5, kinematics.n_other)
    np.testing.assert_array_equal(q_leg, q[:, [tulip.joint_index(n) for n in tulip.leg_joint_names]])
    np.testing.assert_array_equal(kinematics.join(q_leg, q_other), q)
    np.testing.assert_array_equal(kinematics.join(*kinematics.split(q[0])), q[0])


def test_arms_and_head_move_the_com_but_not_the_feet(kinematics: LegKinematics, tulip: Robot) -> None:
    q_leg, q_other = kinematics.split(tulip.q_standing_rad)
    raised = q_other.copy()
    raised[kinematics.other_joint_names.index("left_shoulder_pitch")] = -1.0
    task = kinematics.right.task_function
    before, after = np.asarray(task(q_leg, q_other)[0]), np.asarray(task(q_leg, raised)[0])
    assert abs(after[0, 0] - before[0, 0]) > 1e-3
    np.testing.assert_array_equal(after[3:], before[3:])


# ---- a robot that is not quite TULip: unaligned and negative axes, rotated joint placements ---


def _perturbed_robot(folder: Path) -> Robot:
    urdf = folder / "tulip.urdf"
    text = urdf.read_text()

    def edit_joint(name: str, axis: str | None = None, rpy: str | None = None) -> None:
        nonlocal text
        pattern = re.compile(rf'(<joint name="{name}".*?</joint>)', re.DOTALL)
        block = pattern.search(text)
        if block is None:
            raise AssertionError(f"no joint {name} in the URDF")
        new = block.group(1)
        if axis is not None:
            new = re.sub(r'<axis xyz="[^"]*"/>', f'<axis xyz="{axis}"/>', new)
        if rpy is not None:
            new = re.sub(r'(<origin xyz="[^"]*") rpy="[^"]*"', rf'\1 rpy="{rpy}"', new)
        text = text.replace(block.group(1), new)

    edit_joint("left_knee", axis="0 -1 0")
    edit_joint("right_ankle_pitch", axis="0.6 0.8 0")
    edit_joint("left_hip_roll", rpy="0.1 -0.05 0.2")
    edit_joint("right_hip_yaw", rpy="0 0.1 -0.1")
    edit_joint("head_pitch", axis="0.3 0.9 0.316227766")
    edit_joint("left_sole_joint", rpy="0 0 0.05")
    urdf.write_text(text)
    return load_robot(folder)


def test_a_generic_robot_matches_pinocchio(robot_copy: Path) -> None:
    robot = _perturbed_robot(robot_copy)
    shortnames = {
        robot.pinocchio_fixed_base.joints[i].shortname() for i in range(1, robot.pinocchio_fixed_base.njoints)
    }
    assert "JointModelRevoluteUnaligned" in shortnames
    for stance in SIDES:
        _check_against_pinocchio(robot, stance, _configurations(robot, seed=8, n=8))


def test_a_robot_without_a_full_leg_is_refused(robot_copy: Path) -> None:
    urdf = robot_copy / "tulip.urdf"
    text = urdf.read_text()
    # Hang the left sole on the shank: the ankle joints no longer move it.
    text = text.replace(
        '<joint name="left_sole_joint" type="fixed">\n    <parent link="left_foot"/>',
        '<joint name="left_sole_joint" type="fixed">\n    <parent link="left_shank"/>',
    )
    urdf.write_text(text)
    with pytest.raises(KinematicsError, match="left leg joints"):
        LegKinematics(load_robot(robot_copy))


def test_batched_evaluation_densifies_sparse_outputs() -> None:
    x = ca.SX.sym("x", 2)
    function = ca.Function("sparse", [x], [ca.diag(x), x[0] * 3])
    assert not function.sparsity_out(0).is_dense()
    values = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]])
    diagonal, scaled = evaluate_batch(function, values)
    np.testing.assert_array_equal(diagonal, [np.diag(v) for v in values])
    assert scaled.shape == (3, 1)
    np.testing.assert_array_equal(scaled[:, 0], 3 * values[:, 0])
