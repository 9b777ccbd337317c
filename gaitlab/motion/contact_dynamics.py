"""Joint torques of a keyframe motion with the contacts it declares (a robot lying, kneeling, sitting).

Model, per sample:

- the torso is at rest at its planned orientation (`MotionSamples.rpy_torso_in_world_rad`); the joints
  move as planned (q, q̇, q̈). A get-up is slow, so the base's own accelerations are left out;
- each declared contact link touches the ground at its lowest points: the corners of its collision
  boxes, points on the rims of its cylinders, the bottoms of its spheres (a foot: its sole corners)
  within `CONTACT_BAND_M` of its lowest one;
- the ground's forces at those points are the least-squares solution (`scipy.optimize.nnls`) of the
  six floating-base rows of the equation of motion, M(q) a + h(q, v) = Sᵀ τ + Σ Jᵢᵀ fᵢ, each fᵢ a
  non-negative combination of the four edges of a friction pyramid (coefficient μ) inscribed in the
  cone; a small `FORCE_REGULARISATION` picks the smallest forces among the many that balance;
- the joint torques are the joint rows of the same equation with those forces, plus armature ⊙ q̈.

The base-wrench `residual` is what the declared contacts cannot carry (the posture would tip or slide):
zero when they hold the robot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import nnls

from gaitlab.motion.load import Motion, contact_links, foot_links
from gaitlab.motion.sample import MotionSamples
from runtime.maths.rotations import rpy_to_matrix
from runtime.robot.model import Robot
from runtime.robot.side import SIDES

CONTACT_BAND_M = 0.01
"""Points of a contact link within this of its lowest point touch the ground [m]."""
RIM_POINTS = 8
"""Points on each end circle of a cylinder."""
FORCE_REGULARISATION = 1e-6
"""Weight of |λ|² in the force solve (relative to the wrench residual [N, N·m])."""
PYRAMID_EDGES = 4
BEARING_SHARE = 0.01
"""A declared link bears weight when the ground pushes it with more than this share of the weight."""


@dataclass(frozen=True)
class ContactTorques:
    """Per sample: joint torques [N·m] (robot order), the ground's force on each foot [N] (world axes),
    the total contact force [N] and the base wrench the contacts cannot carry [N, N·m]."""

    tau_Nm: np.ndarray
    force_feet_in_world_N: np.ndarray
    """(n, 2, 3) left, right."""
    cop_feet_in_world_m: np.ndarray
    """(n, 2, 3) centre of pressure of each foot (its sole centre while it carries nothing), in a frame at
    the torso's origin with world axes."""
    total_force_N: np.ndarray
    residual: np.ndarray
    """(n, 6) uncarried base wrench, torso axes: force [N], moment about the torso origin [N·m]."""
    points: list[tuple[tuple[str, ...], np.ndarray, np.ndarray]]
    """Per sample: the contact points' links, positions [m] (p, 3) in the torso-origin frame with world
    axes, and the ground's forces on them [N] (p, 3), world axes."""
    contact_gap_m: np.ndarray
    """(n,) of the declared links that bear weight (`BEARING_SHARE`), how far the highest one's lowest
    point is above the lowest one's [m]: they cannot all touch one floor when this is large."""
    below_ground_m: np.ndarray
    """(n,) how far any link reaches below the weight-bearing links' floor [m] (it would touch first)."""

    @classmethod
    def none(cls, samples: int, nq: int) -> ContactTorques:
        """Zero torques and forces for `samples` samples of `nq` joints (a motion played by PD alone)."""
        return cls(
            tau_Nm=np.zeros((samples, nq)),
            force_feet_in_world_N=np.zeros((samples, 2, 3)),
            cop_feet_in_world_m=np.zeros((samples, 2, 3)),
            total_force_N=np.zeros(samples),
            residual=np.zeros((samples, 6)),
            points=[((), np.zeros((0, 3)), np.zeros((0, 3)))] * samples,
            contact_gap_m=np.zeros(samples),
            below_ground_m=np.zeros(samples),
        )


def shape_points_in_link(robot: Robot, link: str) -> np.ndarray:
    """(p, 3) candidate contact points of a link in its own frame [m]."""
    feet = foot_links(robot)
    if link in feet:
        side = feet[link]
        sole = robot.resolved.soles[side].transform_sole_to_link
        corners = robot.contact_corners_in_sole_m(side)
        return corners @ sole[:3, :3].T + sole[:3, 3]
    points = []
    for geometry in robot.tree.links[link].collisions:
        size = np.asarray(geometry.size_m, dtype=float)
        if geometry.kind == "box":
            local = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * size / 2
        elif geometry.kind == "cylinder":
            angle = np.arange(RIM_POINTS) * 2 * np.pi / RIM_POINTS
            ring = np.column_stack([np.cos(angle), np.sin(angle)]) * size[0]
            local = np.vstack(
                [np.column_stack([ring, np.full(RIM_POINTS, z)]) for z in (-size[1] / 2, size[1] / 2)]
            )
        elif geometry.kind == "sphere":
            local = np.vstack([np.eye(3), -np.eye(3)]) * size[0]
        else:  # a mesh: its bounding box is close enough for where it touches the ground
            local = np.zeros((1, 3))
        transform = geometry.transform_geometry_to_link
        points.append(local @ transform[:3, :3].T + transform[:3, 3])
    return np.vstack(points)


def _pyramid(mu: float) -> np.ndarray:
    """(3, 4) unit edges of the friction pyramid inscribed in the cone of coefficient `mu`."""
    angle = np.arange(PYRAMID_EDGES) * 2 * np.pi / PYRAMID_EDGES
    edges = np.vstack(
        [mu * np.cos(angle) / np.sqrt(2), mu * np.sin(angle) / np.sqrt(2), np.ones(PYRAMID_EDGES)]
    )
    return edges / np.linalg.norm(edges, axis=0)


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def contact_torques(robot: Robot, motion: Motion, samples: MotionSamples) -> ContactTorques:
    """The torques and forces of `samples` with the contacts `motion` declares (module docstring)."""
    import pinocchio as pin

    model = robot.pinocchio_floating_base
    data = model.createData()
    nv_index = 6 + robot.pinocchio_q_index  # revolute joints: one velocity per configuration entry
    feet = foot_links(robot)
    points_in_link = {link: shape_points_in_link(robot, link) for link in contact_links(robot)}
    frame_of = {link: model.getFrameId(link) for link in points_in_link}
    pyramid = _pyramid(motion.friction_coefficient)
    weight_N = pin.computeTotalMass(model) * float(np.linalg.norm(model.gravity.linear))
    n = len(samples.time_s)
    tau = np.zeros((n, robot.nq))
    force_feet = np.zeros((n, 2, 3))
    cop_feet = np.zeros((n, 2, 3))
    total = np.zeros((n, 3))
    residual = np.zeros((n, 6))
    gap, below = np.zeros(n), np.zeros(n)
    points: list[tuple[tuple[str, ...], np.ndarray, np.ndarray]] = []
    q = pin.neutral(model)
    v = np.zeros(model.nv)
    a = np.zeros(model.nv)
    for k in range(n):
        rotation = rpy_to_matrix(samples.rpy_torso_in_world_rad[k])
        q[3:7] = pin.Quaternion(rotation).coeffs()
        q[7:] = robot.to_pinocchio(samples.q_rad[k])
        v[nv_index], a[nv_index] = samples.qd_rad_s[k], samples.qdd_rad_s2[k]
        generalized = pin.rnea(model, data, q, v, a)  # base rows in the base frame
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        jacobians, owners = [], []
        world_of = {
            link: points @ data.oMf[frame_of[link]].rotation.T + data.oMf[frame_of[link]].translation
            for link, points in points_in_link.items()
        }
        declared = motion.keyframes[samples.segment_index[k]].contacts
        lowest = {link: float(world[:, 2].min()) for link, world in world_of.items()}
        for link in declared:
            world = world_of[link]
            joint = model.frames[frame_of[link]].parentJoint
            origin = data.oMi[joint].translation
            jacobian = pin.getJointJacobian(model, data, joint, pin.LOCAL_WORLD_ALIGNED)
            for point in world[world[:, 2] <= world[:, 2].min() + CONTACT_BAND_M]:
                jacobians.append(jacobian[:3] - _skew(point - origin) @ jacobian[3:])
                owners.append((link, point))
        # J maps the generalised velocity (the base's in its own axes, as rnea's base rows) to the
        # point's velocity in world axes: Jᵀ f of a world-axes force is a generalised force
        base = generalized[:6]
        if jacobians:
            stacked = np.array(jacobians)  # (p, 3, nv)
            matrix = np.concatenate([stacked[p][:, :6].T @ pyramid for p in range(len(owners))], axis=1)
            augmented = np.vstack([matrix, np.sqrt(FORCE_REGULARISATION) * np.eye(matrix.shape[1])])
            weights, _ = nnls(augmented, np.concatenate([base, np.zeros(matrix.shape[1])]), maxiter=5000)
            forces = (pyramid @ weights.reshape(len(owners), PYRAMID_EDGES).T).T  # (p, 3) world axes
            carried = matrix @ weights
            joint_part = np.einsum("pjv,pj->v", stacked[:, :, nv_index], forces)
        else:
            forces, carried, joint_part = np.zeros((0, 3)), np.zeros(6), np.zeros(robot.nq)
        loads: dict[str, float] = {}
        for p, (owner, _) in enumerate(owners):
            loads[owner] = loads.get(owner, 0.0) + float(forces[p][2])
        bearing = [link for link, load in loads.items() if load > BEARING_SHARE * weight_N]
        if bearing:
            ground = min(lowest[link] for link in bearing)
            gap[k] = max(lowest[link] for link in bearing) - ground
            below[k] = max(ground - min(lowest.values()), 0.0)
        residual[k] = base - carried
        points.append(
            (
                tuple(o for o, _ in owners),
                np.array([p for _, p in owners]).reshape(-1, 3),
                np.asarray(forces).reshape(-1, 3),
            )
        )
        tau[k] = generalized[nv_index] - joint_part + robot.armature_kgm2 * samples.qdd_rad_s2[k]
        total[k] = forces.sum(axis=0)
        for link, side in feet.items():
            mine = [p for p, (owner, _) in enumerate(owners) if owner == link]
            f = forces[mine].sum(axis=0) if mine else np.zeros(3)
            force_feet[k, SIDES.index(side)] = f
            if f[2] > 1e-9:
                cop_feet[k, SIDES.index(side)] = sum(forces[p][2] * owners[p][1] for p in mine) / f[2]
            else:
                cop_feet[k, SIDES.index(side)] = data.oMf[
                    model.getFrameId(robot.sole_frame(side))
                ].translation
    return ContactTorques(tau, force_feet, cop_feet, total, residual, points, gap, below)
