"""Task-space postures relative to the stance foot (paper §3.1, Fig. 2).

A posture is the 12-D task vector x = [p_com (3), p_swing (3), rpy_torso (3), rpy_swing (3)], all in
the stance foot's sole frame S: CoM and swing-sole positions [m], torso and swing-sole roll-pitch-
yaw [rad]. In double support the "swing" foot is the other foot, held still on the ground.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runtime.maths.rotations import invert, matrix_to_rpy, rpy_to_matrix, transform
from runtime.robot.side import Side

COM, SWING, TORSO_RPY, SWING_RPY = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)
"""Slices of the task vector."""
SWING_POSE = np.r_[np.arange(SWING.start, SWING.stop), np.arange(SWING_RPY.start, SWING_RPY.stop)]
"""Indices of the swing sole's pose (position, then RPY) in the task vector."""


@dataclass(frozen=True)
class Posture:
    """A task vector in the stance sole frame; see the module docstring for units."""

    vector: np.ndarray

    @classmethod
    def of(
        cls,
        position_com_in_stance_m: np.ndarray,
        position_swing_in_stance_m: np.ndarray,
        rpy_torso_in_stance_rad: np.ndarray,
        rpy_swing_in_stance_rad: np.ndarray,
    ) -> Posture:
        return cls(
            np.concatenate(
                [
                    position_com_in_stance_m,
                    position_swing_in_stance_m,
                    rpy_torso_in_stance_rad,
                    rpy_swing_in_stance_rad,
                ]
            ).astype(float)
        )

    @property
    def position_com_in_stance_m(self) -> np.ndarray:
        return self.vector[COM]

    @property
    def position_swing_in_stance_m(self) -> np.ndarray:
        return self.vector[SWING]

    @property
    def rpy_torso_in_stance_rad(self) -> np.ndarray:
        return self.vector[TORSO_RPY]

    @property
    def rpy_swing_in_stance_rad(self) -> np.ndarray:
        return self.vector[SWING_RPY]

    def transform_swing_to_stance(self) -> np.ndarray:
        """4×4 pose of the swing sole in the stance sole frame (read-only: computed once per posture,
        since every stage of the pipeline asks for the phases' foot poses again)."""
        cached: np.ndarray | None = self.__dict__.get("_transform_swing_to_stance")
        if cached is None:
            cached = transform(self.position_swing_in_stance_m, rpy_to_matrix(self.rpy_swing_in_stance_rad))
            cached.flags.writeable = False
            object.__setattr__(self, "_transform_swing_to_stance", cached)
        return cached

    def with_stance_swapped(self) -> Posture:
        """The same physical posture expressed with the other foot as stance (joint angles unchanged)."""
        transform_old_to_new = invert(self.transform_swing_to_stance())
        rotation = transform_old_to_new[:3, :3]
        com = rotation @ self.position_com_in_stance_m + transform_old_to_new[:3, 3]
        torso = rotation @ rpy_to_matrix(self.rpy_torso_in_stance_rad)
        return Posture.of(
            com,
            transform_old_to_new[:3, 3],
            matrix_to_rpy(torso),
            matrix_to_rpy(transform_old_to_new[:3, :3]),
        )

    def expressed_for(self, stance: Side, expressed_stance: Side) -> Posture:
        """This posture, given with `expressed_stance` as the stance foot, with `stance` as the stance foot."""
        return self if stance is expressed_stance else self.with_stance_swapped()

    def mirrored(self) -> Posture:
        """Mirror image in the stance frame's x–z plane (y → −y, roll → −roll, yaw → −yaw)."""
        flip = np.array([1.0, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, -1.0, 1.0, -1.0])
        return Posture(self.vector * flip)
