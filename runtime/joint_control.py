"""The joint controllers of `controllers/` set up with one robot's numbers, and where the player's
feed-forward torque comes from.

`controllers` takes arrays and small parameters only; this module is where a `Robot` is turned
into them (limits, the pinocchio model and its joint order, the sole frames).
"""

from __future__ import annotations

import enum

from controllers.gravity import GravityCompensation
from controllers.guard import SafetyGuard
from runtime.errors import ConfigurationError
from runtime.robot.model import Robot
from runtime.robot.side import Side
from runtime.table import JointTable


class GravitySource(enum.StrEnum):
    """Where the feed-forward torque the player adds to its PD (eq. 11) comes from each tick."""

    TABLE = "table"
    """The best the table holds: `inverse_dynamics` for a version-2 table, `gravity` for version 1."""
    INVERSE_DYNAMICS = "inverse_dynamics"
    """The table's `tau_feedforward_Nm`: the planned motion's inverse dynamics with its contact
    (version 2 tables only)."""
    GRAVITY = "gravity"
    """The table's `tau_gravity_Nm` column: eq. (13) computed offline at the planned posture."""
    ONLINE = "online"
    """`controllers.gravity.GravityCompensation` at the tick's q_d, computed on board."""
    OFF = "off"
    """No gravity compensation: PD only (for comparison)."""


def feedforward_column(table: JointTable, source: GravitySource) -> str:
    """The table column the player feeds forward for `source` (`ONLINE` and `OFF`: τ_g, which the
    player replaces). Raises `ConfigurationError` for inverse dynamics from a version-1 table."""
    if source is GravitySource.INVERSE_DYNAMICS and not table.has_inverse_dynamics:
        raise ConfigurationError(
            f"table '{table.metadata.get('gait')}' is format version {table.format_version}: it has no "
            "inverse dynamics (tau_feedforward_Nm); export it again, or feed forward gravity"
        )
    if source in (GravitySource.TABLE, GravitySource.INVERSE_DYNAMICS) and table.has_inverse_dynamics:
        return "tau_feedforward_Nm"
    return "tau_gravity_Nm"


def safety_guard(robot: Robot) -> SafetyGuard:
    """The controller guard with the robot's position and torque limits."""
    limits = robot.limits
    return SafetyGuard(robot.joint_names, limits.lower_rad, limits.upper_rad, limits.torque_Nm)


def gravity_compensation(robot: Robot) -> GravityCompensation:
    """Online eq. (13) for the robot (fixed-base pinocchio model, robot joint order, both soles)."""
    return GravityCompensation(
        robot.pinocchio_fixed_base,
        robot.pinocchio_q_index,
        robot.sole_frame(Side.LEFT),
        robot.sole_frame(Side.RIGHT),
    )
