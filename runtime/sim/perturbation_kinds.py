"""The perturbations a robustness sweep knows (`runtime.sim.perturbations` applies them), as plain
data that imports no simulator.

Each kind takes one parameter in SI units (`parameter`, e.g. `height_m`); a sweep steps it in the
kind's display `unit` (mm, deg, ms, ...), `per_si` display units per SI unit."""

from __future__ import annotations

import math
from dataclasses import dataclass

DEG_PER_RAD = 180.0 / math.pi
OPEN_LOOP = "_open_loop"
"""The harness's (`runtime.sim.perturbations.KINDS`) name of a kind played open loop: `<kind>_open_loop`;
the stabilized one is `<kind>`."""


@dataclass(frozen=True)
class Kind:
    """A perturbation: its display unit, the nominal value, the sweep's first step and direction (in
    that unit), and its SI parameter."""

    unit: str
    description: str
    nominal: float
    step: float
    """First sweep step away from nominal (its sign: the harder direction)."""
    limit: float
    """Hardest value a sweep tries."""
    parameter: str
    """The name of its parameter in SI units and radians (the Monte Carlo harness's)."""
    per_si: float = 1.0
    """Display units per SI unit of the parameter."""

    def si(self, value: float) -> float:
        """`value` in the display unit → the parameter in SI units."""
        return value / self.per_si


PERTURBATIONS: dict[str, Kind] = {
    "push_swing_side": Kind(
        "N", "push on the torso toward the swing foot's side", 0.0, 20.0, 400.0, "force_N"
    ),
    "push_stance_side": Kind(
        "N", "push on the torso toward the stance foot's side", 0.0, 20.0, 400.0, "force_N"
    ),
    "push_forward": Kind("N", "push on the torso forward", 0.0, 25.0, 600.0, "force_N"),
    "push_backward": Kind("N", "push on the torso backward", 0.0, 25.0, 600.0, "force_N"),
    "torso_mass": Kind("x", "torso mass (and inertia) factor", 1.0, 0.25, 4.0, "scale"),
    "link_mass": Kind("x", "mass (and inertia) factor of every link", 1.0, 0.1, 3.0, "scale"),
    "torso_com_forward": Kind("mm", "torso CoM shifted forward", 0.0, 10.0, 200.0, "shift_m", 1000.0),
    "friction": Kind("x", "floor and foot sliding friction factor", 1.0, -0.15, 0.05, "scale"),
    "floor_uphill": Kind("deg", "floor rising ahead of the robot", 0.0, 1.0, 20.0, "angle_rad", DEG_PER_RAD),
    "floor_downhill": Kind(
        "deg", "floor falling ahead of the robot", 0.0, 1.0, 20.0, "angle_rad", DEG_PER_RAD
    ),
    "floor_roll_left": Kind(
        "deg", "floor falling to the robot's left", 0.0, 1.0, 20.0, "angle_rad", DEG_PER_RAD
    ),
    "floor_roll_right": Kind(
        "deg", "floor falling to the robot's right", 0.0, 1.0, 20.0, "angle_rad", DEG_PER_RAD
    ),
    "box": Kind("mm", "rigid box under one landing footprint", 0.0, 3.0, 60.0, "height_m", 1000.0),
    "torque": Kind("x", "motor torque constant factor", 1.0, -0.1, 0.1, "scale"),
    "joint_damping": Kind("x", "joint viscous damping and Coulomb friction factor", 1.0, 2.0, 60.0, "scale"),
    "delay": Kind(
        "ms",
        "control delay: the command from state k applied at step k + d",
        0.0,
        2.0,
        60.0,
        "delay_s",
        1000.0,
    ),
    "joint_noise": Kind(
        "deg", "white noise on the joint angle readings (sigma)", 0.0, 0.05, 3.0, "sigma_rad", DEG_PER_RAD
    ),
}
"""Every perturbation kind by name."""
