"""Frames robot.yaml adds to a robot's URDF model, and the IMU's mounting rotation.

- A sole given as a pose relative to a link becomes an operational frame of the pinocchio model
  (`add_pose_frame`), so kinematics, checks and the MuJoCo scene find it by name like a URDF link.
- The IMU reports the orientation of its own frame. Mounted turned in the torso (upside down, on
  its side), that is not the torso's: `quat_torso_to_world_wxyz` composes the reading with the
  mounting rotation R_imu→base taken from the URDF (`imu_mounting_rotation`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from runtime.robot.urdf_tree import UrdfTree

if TYPE_CHECKING:
    import pinocchio as pin


def add_pose_frame(model: pin.Model, name: str, link: str, transform_frame_to_link: np.ndarray) -> int:
    """Add frame `name` at a pose relative to URDF link `link` to a pinocchio model; its frame id."""
    import pinocchio as pin

    parent = model.frames[model.getFrameId(link)]
    placement = parent.placement * pin.SE3(transform_frame_to_link[:3, :3], transform_frame_to_link[:3, 3])
    return int(
        model.addFrame(
            pin.Frame(name, parent.parentJoint, model.getFrameId(link), placement, pin.FrameType.OP_FRAME)
        )
    )


def imu_mounting_rotation(tree: UrdfTree, imu_link: str) -> np.ndarray:
    """R_imu→base: the IMU frame's axes in the root link's frame. Raises `ValueError` unless rigid to the root."""
    if tree.body_of(imu_link) != tree.body_of(tree.root_link):
        raise ValueError(f"IMU frame '{imu_link}' is not fixed to the root link '{tree.root_link}'")
    return tree.transform_link_to_root(imu_link)[:3, :3]


def quat_torso_to_world_wxyz(
    quat_imu_to_world_wxyz: np.ndarray, rotation_imu_to_base: np.ndarray
) -> np.ndarray:
    """The torso's (base link's) orientation from the IMU's: R_base→world = R_imu→world · R_imu→baseᵀ."""
    import pinocchio as pin

    w, x, y, z = np.asarray(quat_imu_to_world_wxyz, dtype=float)
    imu_to_world = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
    xyzw = pin.Quaternion(imu_to_world @ np.asarray(rotation_imu_to_base).T).coeffs()
    wxyz = np.array([xyzw[3], xyzw[0], xyzw[1], xyzw[2]])
    return wxyz if wxyz[0] >= 0 else -wxyz
