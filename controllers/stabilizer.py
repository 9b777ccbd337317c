"""The balance stabilizer: what to add to a table's row, from the measured CoM motion relative to the
soles and the measured foot forces (docs/balance.md).

After Kajita et al. 2010 ("Biped walking stabilization based on linear inverted pendulum tracking",
IROS) and the capture-point (DCM) control and stepping of Englsberger et al. 2011/2015, on a robot
whose joints are compliant (low PD gains plus the inverse-dynamics feed-forward):

- DCM error per loaded foot j: e_j = (c_j + ċ_j/ω) − (c_j,ref + ċ_j,ref/ω), c_j the CoM relative to
  sole j in its level heading frame, ω = √(g / c_j,z); blended over the loaded feet by their loads.
- ZMP feedback: the desired ZMP moves by Δp = k_zmp e. In double support the part of Δp along the
  segment between the soles shifts the planned load split (foot-force difference control: the
  leg-length difference integrates the error between the desired and the measured F_L − F_R, with
  leak), the rest and all of it in single support moves the loaded feet's centres of pressure,
  through ankle torques Δτ_pitch = f Δp_x, Δτ_roll = −f Δp_y, kept inside each sole by a margin.
- Touchdown: a foot planned down that feels no load keeps reaching down (at a rate, to a limit); a
  swinging foot that meets the ground early stays where it met it (at the height above the stance
  sole it was commanded to then) and takes load from the load-split control.
- Sensor trust: while the feet read less than a share of the weight (a load between the corner
  sensors), the load split is not integrated, no foot keeps reaching, and the plan's split of the
  weight stands in for the readings.
- Stepping: in single support, the DCM error predicted at the planned touchdown with the stance CoP
  saturated, e_T = Δp_sat + (e − Δp_sat) exp(ω T), beyond what the next double support absorbs moves
  the swing foot's landing by the excess (rate- and range-limited, never closer to the stance foot
  than a minimum width), and beyond a second bound the foot goes down early (judged on the change
  the step can make after the minimum width: toward the stance side there is little to make).

Foot offsets: each foot j has a horizontal offset o_j from its planned position (the plan's world
axes) and a vertical one z_j; the pelvis follows the planned load, o_c = (1 − s) o_L + s o_R, so a
step put down elsewhere shifts the rest of the gait with it. The stabilizer's output is each sole's
change relative to the pelvis, (o_j − o_c, z_j), and the ankle torques; `runtime.balance` turns the
former into joint angles through the leg Jacobians.

Plain float arithmetic on preallocated state: it runs every control period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GRAVITY_M_S2 = 9.81
AIRBORNE_BEFORE_LANDING_S = 0.05
"""A swinging foot that meets the ground counts as landing early only after this long in the air [s]."""
LANDING_FROM = 0.5
"""Share of its swing after which a foot that meets the ground has landed (before: it scuffed)."""
LIFTED_M = 0.005
"""A swinging foot's landing moves only while it is planned this high above the ground [m]."""
ARRIVE_BEFORE_S = 0.05
"""A moved landing is reached this long before the planned touchdown [s]."""


@dataclass(frozen=True)
class StabilizerGains:
    """Gains and limits (SI units; robot.yaml's `stabilizer` section and the robot's model)."""

    mass_kg: float
    """Robot mass M [kg]."""
    sole_half_size_m: tuple[float, float]
    """Half length and half width of the soles' contact rectangle [m]."""
    zmp_gain: float
    """k_zmp: ZMP offset per DCM error [m/m]."""
    cop_margin_m: float
    """The commanded centre of pressure stays this far inside each sole [m]."""
    force_difference_m_per_N_s: float
    """Leg-length difference rate per load-split error [m/(N·s)]."""
    force_difference_leak_s: float
    """Time constant returning the leg-length difference to zero [s]."""
    max_leg_difference_m: float
    """Largest leg-length difference (either way) [m]."""
    reach_rate_m_s: float
    """Speed at which a foot planned down and not loaded keeps reaching down [m/s]."""
    max_reach_m: float
    """Farthest such a foot reaches below its planned height [m]."""
    reach_leak_s: float
    """Time constant returning a loaded foot's reach to zero [s]."""
    step_allowance_m: tuple[float, float]
    """Predicted DCM error at touchdown (forward, sideways) that the double support absorbs [m]."""
    max_step_m: tuple[float, float]
    """Largest change of a landing position (forward, sideways) [m]."""
    step_recovery: float
    """Share of the stance foot's shift from the plan that a landing takes back (0 to 1)."""
    step_rate_m_s: float
    """Speed at which a swinging foot's landing position may move [m/s]."""
    min_step_width_m: float
    """Closest a landing may come to the stance sole sideways, centre to centre [m]."""
    early_landing_m: float
    """Predicted excess DCM error beyond which the swinging foot goes down at once [m]."""
    early_landing_rate_m_s: float
    """Speed at which it goes down then [m/s]."""
    trusted_load_share: float
    """The foot sensors steer the load split and the touchdown only while the two feet read at least
    this share of the robot's weight (a load on a sole's edge between the corner sensors is unseen)."""
    contact_force_N: float
    """A foot counts as loaded above this normal force (for the DCM blend and the load split) [N]."""


def _clip(value: float, low: float, high: float) -> float:
    return low if value < low else high if value > high else value


def _toward(value: float, target: float, step: float) -> float:
    """`value` moved toward `target` by at most `step`."""
    return target if abs(target - value) <= step else value + math.copysign(step, target - value)


class Stabilizer:
    """The stabilizer's state (foot offsets, leg-length difference, landings); `update` each period.

    Feet are indexed 0 (left) and 1 (right). Arrays given to `update` are read, the outputs are
    written into `ankle_torque_Nm` (2, 2: pitch, roll per foot) and `sole_offset_m` (2, 3: each
    sole's change relative to the pelvis in the plan's world axes, x, y, z) [m].
    """

    def __init__(self, gains: StabilizerGains, period_s: float):
        self.gains = gains
        self.dt = period_s
        self.ankle_torque_Nm = np.zeros((2, 2))
        self.sole_offset_m = np.zeros((2, 3))
        self._load_N = np.zeros(2)
        """Each foot's normal force the stabilizer works with: measured, or planned when not trusted [N]."""
        self.dcm_error_m = np.zeros(2)
        """Last blended DCM error in the plan's world axes [m] (for logs)."""
        self.offset_m = np.zeros((2, 2))
        self.reset()

    def reset(self) -> None:
        """A new run: every offset and integrator to zero."""
        self.offset_m[:] = 0.0
        self.height_m = [0.0, 0.0]
        """z_j: each foot's vertical offset from reaching and early landing [m]."""
        self.leg_difference_m = 0.0
        self.landed = [False, False]
        """A swinging foot met the ground early and is held where it met it."""
        self.landed_at_m = np.zeros((2, 2))
        """Planned position when it met the ground (its offset then cancels the planned motion)."""
        self.landed_offset_m = np.zeros((2, 2))
        self.landed_height_m = [0.0, 0.0]
        """A landed foot's commanded height above the stance sole when it met the ground [m]."""
        self.was_planned_down = [True, True]
        self.touched = [True, True]
        """The foot has met the ground since it was last planned down."""
        self.lowering = [False, False]
        """The swinging foot is being put down early (stepping)."""
        self.airborne_s = [0.0, 0.0]
        """How long the foot has felt no ground during its swing [s]."""
        self.ankle_torque_Nm[:] = 0.0
        self.sole_offset_m[:] = 0.0
        self.dcm_error_m[:] = 0.0
        self.wanted_right_share = 0.0
        """The load split the stabilizer wants: the right foot's share of the weight."""
        self.both_down = False
        """Both feet are planned down or have landed (the load split applies)."""

    def rotate_offsets(self, yaw_rad: float) -> None:
        """Re-express the foot offsets in a world frame turned by `yaw_rad` (a new table's frame)."""
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        for store in (self.offset_m, self.landed_offset_m, self.landed_at_m):
            for j in range(2):
                x, y = store[j]
                store[j] = (c * x + s * y, -s * x + c * y)

    def update(
        self,
        com_in_sole_m: np.ndarray,
        com_rate_in_sole_m_s: np.ndarray,
        sole_yaw_in_level_rad: np.ndarray,
        right_sole_from_left_m: np.ndarray,
        force_N: np.ndarray,
        in_contact: tuple[bool, bool],
        plan: PlanRow,
    ) -> None:
        """One period. Measured: the CoM relative to each sole in its level heading frame (2, 3) [m]
        and its horizontal rate (2, 2) [m/s], each sole's heading in the level frame (2,) [rad], the
        right sole's position from the left one in the level frame (x, y) [m], each foot's normal force
        (2,) [N] and detected contact; `plan` the table's row."""
        g = self.gains
        o = self.offset_m
        share = plan.right_share
        weight = g.mass_kg * GRAVITY_M_S2
        trusted = float(force_N[0]) + float(force_N[1]) >= g.trusted_load_share * weight
        load = self._load_N
        if trusted:
            load[:] = force_N
            loaded = [in_contact[j] and force_N[j] > g.contact_force_N for j in range(2)]
        else:  # the sensors miss load: the plan's split of the weight stands in for them
            load[:] = ((1.0 - share) * weight, share * weight)
            loaded = [bool(plan.contact[0]), bool(plan.contact[1])]
        pelvis = ((1.0 - share) * o[0, 0] + share * o[1, 0], (1.0 - share) * o[0, 1] + share * o[1, 1])
        error = self._dcm_error(com_in_sole_m, com_rate_in_sole_m_s, load, loaded, pelvis, plan)
        dpx, dpy = g.zmp_gain * error[0], g.zmp_gain * error[1]
        # the level frame's axes against the plan's world axes: the left sole's heading difference
        turn = float(sole_yaw_in_level_rad[0]) - float(plan.sole_yaw_rad[0])
        c, s = math.cos(turn), math.sin(turn)
        rx, ry = float(right_sole_from_left_m[0]), float(right_sole_from_left_m[1])
        segment = (c * rx + s * ry, -s * rx + c * ry)  # left → right sole in the plan's axes
        target_share = share
        if (plan.contact[0] or self.landed[0]) and (plan.contact[1] or self.landed[1]):
            length2 = segment[0] ** 2 + segment[1] ** 2
            along = (dpx * segment[0] + dpy * segment[1]) / length2
            target_share = _clip(share + along, 0.0, 1.0)
            moved = target_share - share
            dpx, dpy = dpx - moved * segment[0], dpy - moved * segment[1]
        self._ankles(dpx, dpy, load, loaded, plan)
        both_down = (plan.contact[0] or self.landed[0]) and (plan.contact[1] or self.landed[1])
        self.wanted_right_share = target_share
        self.both_down = bool(both_down)
        self._load_split(target_share, force_N, bool(both_down) and trusted)
        self._touchdown(in_contact, trusted, plan)
        if plan.contact[0] != plan.contact[1]:
            self._step(error, plan)
        for j in range(2):
            self.sole_offset_m[j, 0] = o[j, 0] - pelvis[0]
            self.sole_offset_m[j, 1] = o[j, 1] - pelvis[1]
        half = 0.5 * self.leg_difference_m
        self.sole_offset_m[0, 2] = self.height_m[0] - half  # a longer leg takes more load
        self.sole_offset_m[1, 2] = self.height_m[1] + half

    def _dcm_error(
        self,
        com: np.ndarray,
        rate: np.ndarray,
        force_N: np.ndarray,
        loaded: list[bool],
        pelvis: tuple[float, float],
        plan: PlanRow,
    ) -> np.ndarray:
        """The DCM error blended over the loaded feet by load, in the plan's world axes [m]."""
        total = 0.0
        ex = ey = 0.0
        feet = [j for j in range(2) if loaded[j]] or [j for j in range(2) if plan.contact[j]]
        for j in feet:
            weight = float(force_N[j]) if loaded[j] else 1.0
            reference = plan.com_in_sole_m[j]
            omega = math.sqrt(GRAVITY_M_S2 / float(reference[2]))
            yaw = float(plan.sole_yaw_rad[j])
            c, s = math.cos(yaw), math.sin(yaw)
            # the planned CoM relative to foot j moves by the pelvis offset less the foot's own
            shift_x, shift_y = pelvis[0] - self.offset_m[j, 0], pelvis[1] - self.offset_m[j, 1]
            ref_x = float(reference[0]) + c * shift_x + s * shift_y
            ref_y = float(reference[1]) - s * shift_x + c * shift_y
            jx = (
                float(com[j, 0])
                + float(rate[j, 0]) / omega
                - ref_x
                - float(plan.com_rate_in_sole_m_s[j, 0]) / omega
            )
            jy = (
                float(com[j, 1])
                + float(rate[j, 1]) / omega
                - ref_y
                - float(plan.com_rate_in_sole_m_s[j, 1]) / omega
            )
            ex += weight * (c * jx - s * jy)
            ey += weight * (s * jx + c * jy)
            total += weight
        self.dcm_error_m[:] = (ex / total, ey / total) if total > 0.0 else (0.0, 0.0)
        return self.dcm_error_m

    def _ankles(self, dpx: float, dpy: float, force_N: np.ndarray, loaded: list[bool], plan: PlanRow) -> None:
        """Ankle torques moving each loaded foot's CoP by (dpx, dpy) (world axes), inside its sole."""
        g = self.gains
        half_x, half_y = g.sole_half_size_m[0] - g.cop_margin_m, g.sole_half_size_m[1] - g.cop_margin_m
        for j in range(2):
            if not loaded[j]:
                self.ankle_torque_Nm[j] = 0.0
                continue
            yaw = float(plan.sole_yaw_rad[j])
            c, s = math.cos(yaw), math.sin(yaw)
            sx, sy = c * dpx + s * dpy, -s * dpx + c * dpy  # in the sole frame
            cop_x, cop_y = float(plan.cop_in_sole_m[j, 0]), float(plan.cop_in_sole_m[j, 1])
            sx = _clip(cop_x + sx, -half_x, half_x) - cop_x
            sy = _clip(cop_y + sy, -half_y, half_y) - cop_y
            f = float(force_N[j])
            self.ankle_torque_Nm[j, 0] = f * sx
            self.ankle_torque_Nm[j, 1] = -f * sy

    def _load_split(self, target_share: float, force_N: np.ndarray, both_down: bool) -> None:
        """Foot-force difference control: the leg-length difference integrates the load-split error."""
        g = self.gains
        error = 0.0
        total = float(force_N[0]) + float(force_N[1])
        if both_down and total > g.contact_force_N:
            error = (1.0 - 2.0 * target_share) * total - (float(force_N[0]) - float(force_N[1]))
        rate = g.force_difference_m_per_N_s * error - self.leg_difference_m / g.force_difference_leak_s
        self.leg_difference_m = _clip(
            self.leg_difference_m + self.dt * rate, -g.max_leg_difference_m, g.max_leg_difference_m
        )

    def _touchdown(self, in_contact: tuple[bool, bool], trusted: bool, plan: PlanRow) -> None:
        """Late touchdown: keep reaching down while the sensors account for the weight (`trusted`:
        else the foot already carries the load they miss); early touchdown: stay where the ground
        was met (at the height above the stance sole it was commanded to then), the load then
        coming from the load-split control rather than from a leg pressed toward the plan's floor."""
        g = self.gains
        for j in range(2):
            planned = bool(plan.contact[j])
            if not planned and self.was_planned_down[j]:  # lift-off: the swing starts as planned
                self.touched[j] = self.landed[j] = self.lowering[j] = False
                self.airborne_s[j] = 0.0
                self.height_m[j] = 0.0
            self.was_planned_down[j] = planned
            if planned:
                self.landed[j] = self.lowering[j] = False
                self.touched[j] = self.touched[j] or in_contact[j] or not trusted
                if not self.touched[j]:
                    self.height_m[j] = max(-g.max_reach_m, self.height_m[j] - g.reach_rate_m_s * self.dt)
                else:
                    self.height_m[j] *= 1.0 - self.dt / g.reach_leak_s
                continue
            if not in_contact[j]:
                self.airborne_s[j] += self.dt
            elif (
                not self.landed[j]
                and self.airborne_s[j] >= AIRBORNE_BEFORE_LANDING_S
                and (plan.swing_progress[j] >= LANDING_FROM or self.lowering[j])
            ):
                self.landed[j] = self.touched[j] = True
                self.landed_at_m[j] = plan.sole_position_m[j, :2]
                self.landed_offset_m[j] = self.offset_m[j]
                commanded = float(plan.sole_position_m[j, 2] - plan.sole_position_m[1 - j, 2])
                self.landed_height_m[j] = commanded + self.height_m[j] - self.height_m[1 - j]
            if self.landed[j]:
                # hold the foot where it met the ground: cancel the planned motion since then
                self.offset_m[j] = self.landed_offset_m[j] - (
                    plan.sole_position_m[j, :2] - self.landed_at_m[j]
                )
                stance = 1 - j
                planned_above = float(plan.sole_position_m[j, 2] - plan.sole_position_m[stance, 2])
                self.height_m[j] = self.landed_height_m[j] - planned_above + self.height_m[stance]

    def _step(self, error: np.ndarray, plan: PlanRow) -> None:
        """Move the swinging foot's landing by the DCM error the ankles will not absorb by then."""
        g = self.gains
        stance = 0 if plan.contact[0] else 1
        swing = 1 - stance
        if self.landed[swing] or self.airborne_s[swing] <= 0.0 or plan.sole_position_m[swing, 2] < LIFTED_M:
            return  # a foot on the ground stays where it is
        reference = plan.com_in_sole_m[stance]
        omega = math.sqrt(GRAVITY_M_S2 / float(reference[2]))
        grow = math.exp(omega * float(plan.time_to_touchdown_s[swing]))
        yaw = float(plan.sole_yaw_rad[stance])
        c, s = math.cos(yaw), math.sin(yaw)
        ex, ey = float(error[0]), float(error[1])
        fx, fy = c * ex + s * ey, -s * ex + c * ey  # in the stance sole's heading frame
        cop_x, cop_y = float(plan.cop_in_sole_m[stance, 0]), float(plan.cop_in_sole_m[stance, 1])
        reach = (g.sole_half_size_m[0] - g.cop_margin_m, g.sole_half_size_m[1] - g.cop_margin_m)
        # the stance foot's shift from the plan, in its heading frame: the landing takes back a share
        shift_x = c * self.offset_m[stance, 0] + s * self.offset_m[stance, 1]
        shift_y = -s * self.offset_m[stance, 0] + c * self.offset_m[stance, 1]
        target = []
        for value, cop, half, allowance, largest, shift in zip(
            (fx, fy), (cop_x, cop_y), reach, g.step_allowance_m, g.max_step_m, (shift_x, shift_y), strict=True
        ):
            gain = max(g.zmp_gain, 1.0)
            saturated = (_clip(cop + gain * value, -half, half) - cop) / gain  # held by the CoP
            predicted = saturated + (value - saturated) * grow
            excess = predicted - _clip(predicted, -allowance, allowance)
            target.append(_clip(excess - g.step_recovery * shift, -largest, largest))
        # never closer to the stance sole than the minimum width (sideways, in its heading frame)
        side = 1.0 if swing == 0 else -1.0
        dx = float(plan.landing_position_m[swing, 0] - plan.sole_position_m[stance, 0])
        dy = float(plan.landing_position_m[swing, 1] - plan.sole_position_m[stance, 1])
        landing_y = -s * dx + c * dy
        if side * (landing_y + target[1]) < g.min_step_width_m:
            target[1] = side * g.min_step_width_m - landing_y
        # going down early helps only with the change of landing the step can make (not toward the
        # stance side beyond the minimum width: a foot put down there carries nothing)
        early = math.hypot(target[0] + g.step_recovery * shift_x, target[1] + g.step_recovery * shift_y)
        goal = (
            self.offset_m[stance, 0] + c * target[0] - s * target[1],
            self.offset_m[stance, 1] + s * target[0] + c * target[1],
        )
        # smoothly, to arrive shortly before the planned touchdown, and never faster than the rate
        left = max(float(plan.time_to_touchdown_s[swing]) - ARRIVE_BEFORE_S, self.dt)
        for axis in range(2):
            distance = abs(goal[axis] - self.offset_m[swing, axis])
            step = min(g.step_rate_m_s * self.dt, distance * self.dt / left)
            self.offset_m[swing, axis] = _toward(self.offset_m[swing, axis], goal[axis], step)
        if early > g.early_landing_m:
            self.lowering[swing] = True
        if self.lowering[swing]:
            self.height_m[swing] -= g.early_landing_rate_m_s * self.dt


@dataclass(frozen=True)
class PlanRow:
    """One row of the plan the stabilizer reads (`runtime.balance.plan.BalancePlan` row views)."""

    contact: np.ndarray
    com_in_sole_m: np.ndarray
    com_rate_in_sole_m_s: np.ndarray
    right_share: float
    cop_in_sole_m: np.ndarray
    sole_position_m: np.ndarray
    sole_yaw_rad: np.ndarray
    time_to_touchdown_s: np.ndarray
    landing_position_m: np.ndarray
    swing_progress: np.ndarray
