"""Hip strategy: the torso rolled toward a sideways fall the ankle cannot stop (docs/balance.md).

In single support the ankle can hold the divergent component of motion (DCM) only while it stays
over the stance sole. When the DCM predicted at the planned touchdown, with the stance CoP
saturated at the sole's edge, passes the outer edge by more than `trigger_m`, a step cannot catch it
(the swing foot is on the other side). Accelerating the torso's roll toward the fall then gives the
body a centroidal angular momentum rate L̇_x, and the ground's sideways force becomes
F_y = M g (c_y − p_y)/h + L̇_x / h: the centroidal moment pivot leaves the sole (the CMP of Popovic,
Goswami & Herr 2005; the flywheel capture point of Pratt et al. 2006; Hofmann et al. 2009's
angular-momentum CoM control). The roll is commanded as a hip-roll angle, the stance hip by the
full angle while the other foot swings, both hips once both feet are down, rising with a smooth
step over `rise_s`, held until both feet are down, then returning over `return_s`.

Plain float arithmetic: it runs every control period; the decision is taken once, at the trigger.
"""

from __future__ import annotations


class HipStrategy:
    """The hip-roll angle of the strategy [rad] (`update` each period; `angle_rad` signed about x)."""

    def __init__(self, max_angle_rad: float, rise_s: float, return_s: float, trigger_m: float, period_s: float):
        self.max_angle_rad = max_angle_rad
        self.rise_s = rise_s
        self.return_s = return_s
        self.trigger_m = trigger_m
        self.dt = period_s
        self.reset()

    def reset(self) -> None:
        """A new run: no roll."""
        self.active = False
        self.stance = 0
        """The stance foot when it started (0 left, 1 right)."""
        self.sign = 0.0
        """+1: the fall is toward +y (the hip-roll angles increase), −1 toward −y."""
        self.elapsed_s = 0.0
        self.level = 0.0
        """Share of the full angle applied (0 to 1)."""
        self.returning = False

    def update(self, sideways_excess_m: float, stance: int, single_support: bool, both_down: bool) -> None:
        """One period. `sideways_excess_m`: the stepping's predicted DCM error at touchdown beyond
        what the double support absorbs, sideways in the stance sole's heading frame [m] (+y left),
        `stance` the stance foot (0 left, 1 right) while `single_support`; `both_down`: both feet
        are down (planned or landed)."""
        outward = 1.0 if stance == 0 else -1.0  # the stance sole's outer side
        if not self.active:
            if single_support and outward * sideways_excess_m > self.trigger_m and self.max_angle_rad > 0.0:
                self.active, self.stance, self.sign = True, stance, outward
                self.elapsed_s, self.level, self.returning = 0.0, 0.0, False
            return
        self.elapsed_s += self.dt
        if not self.returning:
            x = min(1.0, self.elapsed_s / self.rise_s)
            self.level = x * x * (3.0 - 2.0 * x)  # smooth step
            if x >= 1.0 and (both_down or self.sign * outward * sideways_excess_m <= 0.0):
                self.returning = True
            return
        self.level = max(0.0, self.level - self.dt / self.return_s)
        if self.level <= 0.0:
            self.active = False

    def hip_roll_rad(self, foot: int, other_share: float) -> float:
        """Hip-roll angle to add to `foot`'s hip [rad]: the full angle on the stance hip, and on the
        other hip `other_share` (0 to 1) of it (0 while that foot swings and keeps its own pose)."""
        if not self.active:
            return 0.0
        angle = self.sign * self.max_angle_rad * self.level
        return angle if foot == self.stance else angle * other_share
