"""The default-gain rule: its stability region against brute force and MuJoCo, its inertias and gravity
stiffnesses against closed forms."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from runtime.robot.default_gains import (
    design_gains,
    gravity_stiffness_Nm_per_rad,
    joint_inertia_kgm2,
    largest_stable_bandwidth_rad_s,
    spectral_radius,
    stable,
)
from runtime.robot.frames import add_pose_frame
from runtime.robot.urdf_tree import read_urdf_tree
from tests.small_urdfs import ANKLE_HEIGHT_M, humanoid_urdf, write

T = 0.001


def _recurrence_matrix(a: float, b: float) -> np.ndarray:
    """State [x_k, y_k, x_{k-1}, y_{k-1}] with y = T q̇: y' = y − a x_{k−1} − b y_{k−1}, x' = x + y'."""
    return np.array([[1, 1, -a, -b], [0, 1, -a, -b], [1, 0, 0, 0], [0, 1, 0, 0]], dtype=float)


def test_stable_region_matches_the_eigenvalues_of_the_recurrence() -> None:
    rng = np.random.default_rng(11)
    for a, b in rng.uniform([0, 0], [0.4, 1.2], (3000, 2)):
        radius = max(abs(np.linalg.eigvals(_recurrence_matrix(a, b))))
        if abs(radius - 1) > 1e-6:  # off the boundary, where rounding decides
            assert stable(a, b) == (radius < 1), (a, b, radius)
        assert spectral_radius(a, b) == pytest.approx(radius, abs=1e-9)


@pytest.mark.parametrize(
    ("b", "side"), [(0.2, 0.9), (0.2, 1.1), (0.5, 0.9), (0.5, 1.1), (0.8, 0.9), (0.8, 1.1)]
)
def test_boundary_a_equals_b_one_minus_b_by_simulating_the_recurrence(b: float, side: float) -> None:
    a = side * b * (1 - b)
    state = np.array([1.0, 0.0, 1.0, 0.0])
    matrix = _recurrence_matrix(a, b)
    for _ in range(20000):
        state = matrix @ state
    grew = abs(state[0]) > 1.0
    assert grew == (side > 1)
    assert stable(a, b) == (side < 1)


def _mujoco_rotor(inertia: float) -> tuple[mujoco.MjModel, mujoco.MjData]:
    xml = f"""<mujoco><option timestep="{T}" integrator="implicitfast" gravity="0 0 0"/>
      <worldbody><body><joint name="j" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="1" diaginertia="{inertia} {inertia} {inertia}"/></body></worldbody>
      <actuator><motor joint="j"/></actuator>
      <sensor><jointpos joint="j"/><jointvel joint="j"/></sensor></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    return model, mujoco.MjData(model)


@pytest.mark.parametrize("side", [0.8, 1.25])
@pytest.mark.parametrize("b", [0.3, 0.7])
def test_mujoco_playing_the_players_law_agrees_with_the_region(b: float, side: float) -> None:
    """The law as runtime/player.py runs it: torque from the sensors of the previous step."""
    inertia = 0.01
    a = side * b * (1 - b)
    kp, kd = a * inertia / T**2, b * inertia / T
    model, data = _mujoco_rotor(inertia)
    data.qpos[0] = 0.1
    mujoco.mj_forward(model, data)
    diverged = False
    for _ in range(8000):
        q, qd = data.sensordata
        data.ctrl[0] = -kp * q - kd * qd
        mujoco.mj_step(model, data)
        if abs(data.qpos[0]) > 1.0:  # ten times the start: growing (stop before MuJoCo's NaN warning)
            diverged = True
            break
    assert diverged == (side > 1), data.qpos[0]
    if not diverged:
        assert abs(data.qpos[0]) < 1e-3


def test_designs_keep_the_inertia_margin_and_carry_their_gravity() -> None:
    inertia = [0.001, 0.04, 0.9, 0.0004]
    gravity = [0.0, 170.0, 20.0, 35.0]
    designs = design_gains(inertia, gravity, T, bandwidth_rad_s=50.0)
    ceiling = largest_stable_bandwidth_rad_s(T, 1.0, 2.0)
    assert ceiling == pytest.approx(2 / 9 / T)
    for design, k_g in zip(designs, gravity, strict=True):
        a, b = design.a_b(T)
        assert stable(2 * a, 2 * b)  # stable with half the inertia
        assert design.kd_Nms_per_rad == pytest.approx(
            2 * math.sqrt(design.kp_Nm_per_rad * design.inertia_kgm2)
        )
        if design.capped:
            assert design.bandwidth_rad_s == pytest.approx(ceiling) and design.kp_Nm_per_rad < 11 * k_g
        else:
            assert design.kp_Nm_per_rad >= 11 * k_g - 1e-9 and design.bandwidth_rad_s >= 50.0
    assert [d.capped for d in designs] == [False, False, False, True]


def test_joint_inertia_is_the_parallel_axis_inertia_of_the_links_moved(tmp_path: Path) -> None:
    """Free ankle roll of the small humanoid: it moves link6 (0.5 kg, I 0.0005) and the 0.2 kg point mass 0.02 below."""
    path = write(tmp_path, humanoid_urdf())
    model = pin.buildModelFromUrdf(str(path))
    joint = model.joints[model.getJointId("left_j6")]
    inertia = joint_inertia_kgm2(model, pin.neutral(model), [joint.idx_v])[0]
    assert inertia == pytest.approx(0.5 * 0.001 + 0.2 * 0.02**2, rel=1e-12)


def test_gravity_stiffness_of_the_stance_ankle_is_m_g_h(tmp_path: Path) -> None:
    """Standing on the left sole, the ankle pitch tips everything above it: K = M g h (h of their CoM)."""
    path = write(tmp_path, humanoid_urdf())
    tree = read_urdf_tree(path)
    model = pin.buildModelFromUrdf(str(path))
    sole = np.eye(4)
    sole[:3, 3] = [0.02, 0.0, -ANKLE_HEIGHT_M]
    add_pose_frame(model, "left_sole", "left_link6", sole)
    below = {"left_link5", "left_link6", "left_ft"}  # on the foot's side of the ankle pitch joint
    mass = moment = 0.0
    ankle = tree.transform_link_to_root("left_link5")[2, 3]
    for name, link in tree.links.items():
        if name in below or link.inertial is None:
            continue
        mass += link.inertial.mass_kg
        moment += link.inertial.mass_kg * (tree.transform_link_to_root(name)[2, 3] - ankle)
    joint = model.joints[model.getJointId("left_j5")]
    k = gravity_stiffness_Nm_per_rad(model, pin.neutral(model), joint.idx_q, "left_sole")
    assert k == pytest.approx(9.81 * moment, rel=1e-6)
    assert mass > 10  # the torso and the other leg
