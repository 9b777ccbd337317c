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
  than a minimum width and never toward the stance side: the swing leg moved toward a fall over the
  stance foot pushes the body outward by reaction), and beyond a second bound the foot goes down
  early (judged on the change the step can make).

Foot offsets: each foot j has a horizontal offset o_j from its planned position (the plan's world
axes) and a vertical one z_j; the pelvis follows the planned load, o_c = (1 − s) o_L + s o_R, so a
step put down elsewhere shifts the rest of the gait with it. The stabilizer's output is each sole's
change relative to the pelvis, (o_j − o_c, z_j), and the ankle torques; `runtime.balance` turns the
former into joint angles through the leg Jacobians.

Compiled (`controllers.compiled`): each part of the law is a function over flat float64 blocks whose
fields the `Layout`s below name (the gains, the state, what is measured, one plan row per period),
so that the balance loop runs it inside its one compiled call per period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from controllers.compiled import Layout, clip, compiled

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

    def block(self, period_s: float) -> np.ndarray:
        """The gains as the compiled law reads them (`GAINS`), with the control period [s]."""
        block = np.zeros(GAINS.size)
        values = [getattr(self, f.name) for f in fields(self)]
        flat = [float(x) for v in values for x in (v if isinstance(v, tuple) else (v,))]
        block[:-1] = flat
        block[DT] = period_s
        return block


GAINS = Layout()
"""The gains block: `StabilizerGains`' fields in their order, then the control period."""
MASS = GAINS.add()
HALF_SIZE = GAINS.add(2)
ZMP_GAIN = GAINS.add()
COP_MARGIN = GAINS.add()
FORCE_DIFFERENCE_RATE = GAINS.add()
FORCE_DIFFERENCE_LEAK = GAINS.add()
MAX_LEG_DIFFERENCE = GAINS.add()
REACH_RATE = GAINS.add()
MAX_REACH = GAINS.add()
REACH_LEAK = GAINS.add()
STEP_ALLOWANCE = GAINS.add(2)
MAX_STEP = GAINS.add(2)
STEP_RECOVERY = GAINS.add()
STEP_RATE = GAINS.add()
MIN_STEP_WIDTH = GAINS.add()
EARLY_LANDING = GAINS.add()
EARLY_LANDING_RATE = GAINS.add()
TRUSTED_LOAD_SHARE = GAINS.add()
CONTACT_FORCE = GAINS.add()
DT = GAINS.add()
"""The control period [s]."""

STATE = Layout()
"""The state block (booleans as 0 and 1). Feet are indexed 0 (left) and 1 (right)."""
OFFSET = STATE.add(2, 2)
"""o_j: each foot's horizontal offset from its planned position, the plan's world axes [m]."""
HEIGHT = STATE.add(2)
"""z_j: each foot's vertical offset from reaching and early landing [m]."""
LEG_DIFFERENCE = STATE.add()
"""The leg-length difference of the load-split control [m]."""
LANDED = STATE.add(2)
"""A swinging foot met the ground early and is held where it met it."""
LANDED_AT = STATE.add(2, 2)
"""Planned position when it met the ground (its offset then cancels the planned motion) [m]."""
LANDED_OFFSET = STATE.add(2, 2)
LANDED_HEIGHT = STATE.add(2)
"""A landed foot's commanded height above the stance sole when it met the ground [m]."""
WAS_PLANNED_DOWN = STATE.add(2)
TOUCHED = STATE.add(2)
"""The foot has met the ground since it was last planned down."""
LOWERING = STATE.add(2)
"""The swinging foot is being put down early (stepping)."""
AIRBORNE = STATE.add(2)
"""How long the foot has felt no ground during its swing [s]."""
ANKLE_TORQUE = STATE.add(2, 2)
"""Output: the ankle torques (pitch, roll) per foot [N·m]."""
SOLE_OFFSET = STATE.add(2, 3)
"""Output: each sole's change relative to the pelvis in the plan's world axes (x, y, z) [m]."""
LOAD = STATE.add(2)
"""Each foot's normal force the law works with: measured, or planned when not trusted [N]."""
DCM_ERROR = STATE.add(2)
"""Last blended DCM error in the plan's world axes [m] (for logs)."""
LOADED = STATE.add(2)
"""The feet the DCM blend and the ankles work with this period."""
WANTED_RIGHT_SHARE = STATE.add()
"""Output: the load split the law wants, the right foot's share of the weight."""
BOTH_DOWN = STATE.add()
"""Output: both feet are planned down or have landed (the load split applies)."""

MEASURED = Layout()
"""What the law reads each period, measured."""
COM_IN_SOLE = MEASURED.add(2, 3)
"""The CoM relative to each sole in its level heading frame [m]."""
COM_RATE_IN_SOLE = MEASURED.add(2, 2)
"""Its horizontal rate [m/s]."""
SOLE_YAW_IN_LEVEL = MEASURED.add(2)
"""Each sole's heading in the level frame [rad]."""
RIGHT_FROM_LEFT = MEASURED.add(2)
"""The right sole's position from the left one in the level frame (x, y) [m]."""
FORCE = MEASURED.add(2)
"""Each foot's normal force [N]."""
IN_CONTACT = MEASURED.add(2)
"""Each foot's detected contact."""

ROW = Layout()
"""One row of the plan (`runtime.balance.plan.BalancePlan`), feet in the order left, right."""
PLAN_CONTACT = ROW.add(2)
PLAN_COM_IN_SOLE = ROW.add(2, 3)
"""Planned CoM relative to each sole, in the sole's heading frame [m]."""
PLAN_COM_RATE = ROW.add(2, 2)
"""Its horizontal rate [m/s]."""
PLAN_RIGHT_SHARE = ROW.add()
"""Planned share of the vertical load on the right foot."""
PLAN_COP = ROW.add(2, 2)
"""Planned centre of pressure of each foot in its sole frame [m]."""
PLAN_SOLE_POSITION = ROW.add(2, 3)
"""Planned sole positions in the row's world frame [m]."""
PLAN_SOLE_YAW = ROW.add(2)
PLAN_TIME_TO_TOUCHDOWN = ROW.add(2)
PLAN_LANDING = ROW.add(2, 3)
"""Where each foot is planned down next, row's world frame [m]."""
PLAN_SWING_PROGRESS = ROW.add(2)
PLAN_FRAME_YAW = ROW.add()
PLAN_COM_ACCEL = ROW.add(3)
ROW_FIELDS = {
    "contact": PLAN_CONTACT,
    "com_in_sole_m": PLAN_COM_IN_SOLE,
    "com_rate_in_sole_m_s": PLAN_COM_RATE,
    "right_share": PLAN_RIGHT_SHARE,
    "cop_in_sole_m": PLAN_COP,
    "sole_position_m": PLAN_SOLE_POSITION,
    "sole_yaw_rad": PLAN_SOLE_YAW,
    "time_to_touchdown_s": PLAN_TIME_TO_TOUCHDOWN,
    "landing_position_m": PLAN_LANDING,
    "swing_progress": PLAN_SWING_PROGRESS,
    "frame_yaw_rad": PLAN_FRAME_YAW,
    "com_accel_in_world_m_s2": PLAN_COM_ACCEL,
}
"""Where each field of a plan row (`runtime.balance.plan.BalancePlan`'s names) goes in `ROW`."""


def pack_rows(n: int, fields: dict[str, np.ndarray]) -> np.ndarray:
    """(n, ROW.size): the plan's `fields` (names of `ROW_FIELDS`, each of n rows; a missing one is
    zero) packed as the compiled law reads them."""
    rows = np.zeros((n, ROW.size))
    for name, value in fields.items():
        flat = np.asarray(value, dtype=float).reshape(n, -1)
        offset = ROW_FIELDS[name]
        rows[:, offset : offset + flat.shape[1]] = flat
    return rows


@compiled
def _toward(value: float, target: float, step: float) -> float:
    """`value` moved toward `target` by at most `step`."""
    return target if abs(target - value) <= step else value + math.copysign(step, target - value)


@compiled
def reset(s: np.ndarray) -> None:
    """A new run: every offset and integrator to zero, both feet planned down and touched."""
    s[:] = 0.0
    for j in range(2):
        s[WAS_PLANNED_DOWN + j] = 1.0
        s[TOUCHED + j] = 1.0


@compiled
def rotate_offsets(s: np.ndarray, yaw_rad: float) -> None:
    """Re-express the foot offsets in a world frame turned by `yaw_rad` (a new table's frame)."""
    c, sn = math.cos(yaw_rad), math.sin(yaw_rad)
    for store in (OFFSET, LANDED_OFFSET, LANDED_AT):
        for j in range(2):
            x, y = s[store + 2 * j], s[store + 2 * j + 1]
            s[store + 2 * j], s[store + 2 * j + 1] = c * x + sn * y, -sn * x + c * y


@compiled
def update(g: np.ndarray, s: np.ndarray, m: np.ndarray, plan: np.ndarray, k: int) -> None:
    """One period: the measured block `m` against row k of `plan`, into the state's outputs."""
    p = plan[k]
    share = p[PLAN_RIGHT_SHARE]
    weight = g[MASS] * GRAVITY_M_S2
    force_left, force_right = m[FORCE], m[FORCE + 1]
    trusted = force_left + force_right >= g[TRUSTED_LOAD_SHARE] * weight
    if trusted:
        for j in range(2):
            s[LOAD + j] = m[FORCE + j]
            s[LOADED + j] = 1.0 if m[IN_CONTACT + j] > 0.0 and m[FORCE + j] > g[CONTACT_FORCE] else 0.0
    else:  # the sensors miss load: the plan's split of the weight stands in for them
        s[LOAD], s[LOAD + 1] = (1.0 - share) * weight, share * weight
        s[LOADED], s[LOADED + 1] = p[PLAN_CONTACT], p[PLAN_CONTACT + 1]
    pelvis_x = (1.0 - share) * s[OFFSET] + share * s[OFFSET + 2]
    pelvis_y = (1.0 - share) * s[OFFSET + 1] + share * s[OFFSET + 3]
    dcm_error(g, s, m, p, pelvis_x, pelvis_y)
    dpx, dpy = g[ZMP_GAIN] * s[DCM_ERROR], g[ZMP_GAIN] * s[DCM_ERROR + 1]
    # the level frame's axes against the plan's world axes: the left sole's heading difference
    turn = m[SOLE_YAW_IN_LEVEL] - p[PLAN_SOLE_YAW]
    c, sn = math.cos(turn), math.sin(turn)
    rx, ry = m[RIGHT_FROM_LEFT], m[RIGHT_FROM_LEFT + 1]
    segment_x, segment_y = c * rx + sn * ry, -sn * rx + c * ry  # left → right sole in the plan's axes
    target_share = share
    both_down = (p[PLAN_CONTACT] > 0.0 or s[LANDED] > 0.0) and (
        p[PLAN_CONTACT + 1] > 0.0 or s[LANDED + 1] > 0.0
    )
    if both_down:
        length2 = segment_x**2 + segment_y**2
        along = (dpx * segment_x + dpy * segment_y) / length2
        target_share = clip(share + along, 0.0, 1.0)
        moved = target_share - share
        dpx, dpy = dpx - moved * segment_x, dpy - moved * segment_y
    ankles(g, s, p, dpx, dpy)
    s[WANTED_RIGHT_SHARE] = target_share
    s[BOTH_DOWN] = 1.0 if both_down else 0.0
    load_split(g, s, m, target_share, both_down and trusted)
    touchdown(g, s, m, p, trusted)
    if p[PLAN_CONTACT] != p[PLAN_CONTACT + 1]:
        step(g, s, p)
    for j in range(2):
        s[SOLE_OFFSET + 3 * j] = s[OFFSET + 2 * j] - pelvis_x
        s[SOLE_OFFSET + 3 * j + 1] = s[OFFSET + 2 * j + 1] - pelvis_y
    half = 0.5 * s[LEG_DIFFERENCE]
    s[SOLE_OFFSET + 2] = s[HEIGHT] - half  # a longer leg takes more load
    s[SOLE_OFFSET + 5] = s[HEIGHT + 1] + half


@compiled
def dcm_error(
    g: np.ndarray, s: np.ndarray, m: np.ndarray, p: np.ndarray, pelvis_x: float, pelvis_y: float
) -> None:
    """The DCM error blended over the loaded feet by load, in the plan's world axes [m]; the
    planned-down feet with equal weights when none is loaded."""
    total = 0.0
    ex = ey = 0.0
    any_loaded = s[LOADED] > 0.0 or s[LOADED + 1] > 0.0
    for j in range(2):
        loaded = s[LOADED + j] > 0.0
        if not (loaded if any_loaded else p[PLAN_CONTACT + j] > 0.0):
            continue
        weight = s[LOAD + j] if loaded else 1.0
        omega = math.sqrt(GRAVITY_M_S2 / p[PLAN_COM_IN_SOLE + 3 * j + 2])
        yaw = p[PLAN_SOLE_YAW + j]
        c, sn = math.cos(yaw), math.sin(yaw)
        # the planned CoM relative to foot j moves by the pelvis offset less the foot's own
        shift_x, shift_y = pelvis_x - s[OFFSET + 2 * j], pelvis_y - s[OFFSET + 2 * j + 1]
        ref_x = p[PLAN_COM_IN_SOLE + 3 * j] + c * shift_x + sn * shift_y
        ref_y = p[PLAN_COM_IN_SOLE + 3 * j + 1] - sn * shift_x + c * shift_y
        jx = (
            m[COM_IN_SOLE + 3 * j]
            + m[COM_RATE_IN_SOLE + 2 * j] / omega
            - ref_x
            - p[PLAN_COM_RATE + 2 * j] / omega
        )
        jy = (
            m[COM_IN_SOLE + 3 * j + 1]
            + m[COM_RATE_IN_SOLE + 2 * j + 1] / omega
            - ref_y
            - p[PLAN_COM_RATE + 2 * j + 1] / omega
        )
        ex += weight * (c * jx - sn * jy)
        ey += weight * (sn * jx + c * jy)
        total += weight
    s[DCM_ERROR], s[DCM_ERROR + 1] = (ex / total, ey / total) if total > 0.0 else (0.0, 0.0)


@compiled
def ankles(g: np.ndarray, s: np.ndarray, p: np.ndarray, dpx: float, dpy: float) -> None:
    """Ankle torques moving each loaded foot's CoP by (dpx, dpy) (world axes), inside its sole."""
    half_x, half_y = g[HALF_SIZE] - g[COP_MARGIN], g[HALF_SIZE + 1] - g[COP_MARGIN]
    for j in range(2):
        if s[LOADED + j] <= 0.0:
            s[ANKLE_TORQUE + 2 * j] = s[ANKLE_TORQUE + 2 * j + 1] = 0.0
            continue
        yaw = p[PLAN_SOLE_YAW + j]
        c, sn = math.cos(yaw), math.sin(yaw)
        sx, sy = c * dpx + sn * dpy, -sn * dpx + c * dpy  # in the sole frame
        cop_x, cop_y = p[PLAN_COP + 2 * j], p[PLAN_COP + 2 * j + 1]
        sx = clip(cop_x + sx, -half_x, half_x) - cop_x
        sy = clip(cop_y + sy, -half_y, half_y) - cop_y
        f = s[LOAD + j]
        s[ANKLE_TORQUE + 2 * j] = f * sx
        s[ANKLE_TORQUE + 2 * j + 1] = -f * sy


@compiled
def load_split(g: np.ndarray, s: np.ndarray, m: np.ndarray, target_share: float, both_down: bool) -> None:
    """Foot-force difference control: the leg-length difference integrates the load-split error."""
    error = 0.0
    total = m[FORCE] + m[FORCE + 1]
    if both_down and total > g[CONTACT_FORCE]:
        error = (1.0 - 2.0 * target_share) * total - (m[FORCE] - m[FORCE + 1])
    rate = g[FORCE_DIFFERENCE_RATE] * error - s[LEG_DIFFERENCE] / g[FORCE_DIFFERENCE_LEAK]
    s[LEG_DIFFERENCE] = clip(s[LEG_DIFFERENCE] + g[DT] * rate, -g[MAX_LEG_DIFFERENCE], g[MAX_LEG_DIFFERENCE])


@compiled
def touchdown(g: np.ndarray, s: np.ndarray, m: np.ndarray, p: np.ndarray, trusted: bool) -> None:
    """Late touchdown: keep reaching down while the sensors account for the weight (`trusted`:
    else the foot already carries the load they miss); early touchdown: stay where the ground
    was met (at the height above the stance sole it was commanded to then), the load then
    coming from the load-split control rather than from a leg pressed toward the plan's floor."""
    dt = g[DT]
    for j in range(2):
        planned = p[PLAN_CONTACT + j] > 0.0
        in_contact = m[IN_CONTACT + j] > 0.0
        if not planned and s[WAS_PLANNED_DOWN + j] > 0.0:  # lift-off: the swing starts as planned
            s[TOUCHED + j] = s[LANDED + j] = s[LOWERING + j] = 0.0
            s[AIRBORNE + j] = 0.0
            s[HEIGHT + j] = 0.0
        s[WAS_PLANNED_DOWN + j] = 1.0 if planned else 0.0
        if planned:
            s[LANDED + j] = s[LOWERING + j] = 0.0
            if in_contact or not trusted:
                s[TOUCHED + j] = 1.0
            if s[TOUCHED + j] <= 0.0:
                s[HEIGHT + j] = max(-g[MAX_REACH], s[HEIGHT + j] - g[REACH_RATE] * dt)
            else:
                s[HEIGHT + j] *= 1.0 - dt / g[REACH_LEAK]
            continue
        stance = 1 - j
        if not in_contact:
            s[AIRBORNE + j] += dt
        elif (
            s[LANDED + j] <= 0.0
            and s[AIRBORNE + j] >= AIRBORNE_BEFORE_LANDING_S
            and (p[PLAN_SWING_PROGRESS + j] >= LANDING_FROM or s[LOWERING + j] > 0.0)
        ):
            s[LANDED + j] = s[TOUCHED + j] = 1.0
            for a in range(2):
                s[LANDED_AT + 2 * j + a] = p[PLAN_SOLE_POSITION + 3 * j + a]
                s[LANDED_OFFSET + 2 * j + a] = s[OFFSET + 2 * j + a]
            commanded = p[PLAN_SOLE_POSITION + 3 * j + 2] - p[PLAN_SOLE_POSITION + 3 * stance + 2]
            s[LANDED_HEIGHT + j] = commanded + s[HEIGHT + j] - s[HEIGHT + stance]
        if s[LANDED + j] > 0.0:
            # hold the foot where it met the ground: cancel the planned motion since then
            for a in range(2):
                s[OFFSET + 2 * j + a] = s[LANDED_OFFSET + 2 * j + a] - (
                    p[PLAN_SOLE_POSITION + 3 * j + a] - s[LANDED_AT + 2 * j + a]
                )
            planned_above = p[PLAN_SOLE_POSITION + 3 * j + 2] - p[PLAN_SOLE_POSITION + 3 * stance + 2]
            s[HEIGHT + j] = s[LANDED_HEIGHT + j] - planned_above + s[HEIGHT + stance]


@compiled
def _step_target(g: np.ndarray, value: float, cop: float, axis: int, grow: float, shift: float) -> float:
    """Along one axis of the stance sole's heading frame: the change of the landing that takes the
    predicted DCM error at touchdown back within what the double support absorbs [m]."""
    half = g[HALF_SIZE + axis] - g[COP_MARGIN]
    allowance, largest = g[STEP_ALLOWANCE + axis], g[MAX_STEP + axis]
    gain = max(g[ZMP_GAIN], 1.0)
    saturated = (clip(cop + gain * value, -half, half) - cop) / gain  # held by the CoP
    predicted = saturated + (value - saturated) * grow
    excess = predicted - clip(predicted, -allowance, allowance)
    return clip(excess - g[STEP_RECOVERY] * shift, -largest, largest)


@compiled
def step(g: np.ndarray, s: np.ndarray, p: np.ndarray) -> None:
    """Move the swinging foot's landing by the DCM error the ankles will not absorb by then."""
    dt = g[DT]
    stance = 0 if p[PLAN_CONTACT] > 0.0 else 1
    swing = 1 - stance
    if (
        s[LANDED + swing] > 0.0
        or s[AIRBORNE + swing] <= 0.0
        or p[PLAN_SOLE_POSITION + 3 * swing + 2] < LIFTED_M
    ):
        return  # a foot on the ground stays where it is
    omega = math.sqrt(GRAVITY_M_S2 / p[PLAN_COM_IN_SOLE + 3 * stance + 2])
    grow = math.exp(omega * p[PLAN_TIME_TO_TOUCHDOWN + swing])
    yaw = p[PLAN_SOLE_YAW + stance]
    c, sn = math.cos(yaw), math.sin(yaw)
    ex, ey = s[DCM_ERROR], s[DCM_ERROR + 1]
    fx, fy = c * ex + sn * ey, -sn * ex + c * ey  # in the stance sole's heading frame
    # the stance foot's shift from the plan, in its heading frame: the landing takes back a share
    ox, oy = s[OFFSET + 2 * stance], s[OFFSET + 2 * stance + 1]
    shift_x, shift_y = c * ox + sn * oy, -sn * ox + c * oy
    target_x = _step_target(g, fx, p[PLAN_COP + 2 * stance], 0, grow, shift_x)
    target_y = _step_target(g, fy, p[PLAN_COP + 2 * stance + 1], 1, grow, shift_y)
    # never closer to the stance sole than the minimum width (sideways, in its heading frame), and
    # never toward it: swinging the leg toward a fall over the stance foot pushes the body outward
    side = 1.0 if swing == 0 else -1.0
    dx = p[PLAN_LANDING + 3 * swing] - p[PLAN_SOLE_POSITION + 3 * stance]
    dy = p[PLAN_LANDING + 3 * swing + 1] - p[PLAN_SOLE_POSITION + 3 * stance + 1]
    landing_y = -sn * dx + c * dy
    if side * (landing_y + target_y) < g[MIN_STEP_WIDTH]:
        target_y = side * g[MIN_STEP_WIDTH] - landing_y
    if side * target_y < 0.0:
        target_y = 0.0
    # going down early helps only with the change of landing the step can make (none toward the
    # stance side: a foot put down there carries nothing)
    recovery = g[STEP_RECOVERY]
    early = math.hypot(target_x + recovery * shift_x, target_y + recovery * shift_y)
    goal_x = ox + c * target_x - sn * target_y
    goal_y = oy + sn * target_x + c * target_y
    # smoothly, to arrive shortly before the planned touchdown, and never faster than the rate
    left = max(p[PLAN_TIME_TO_TOUCHDOWN + swing] - ARRIVE_BEFORE_S, dt)
    for axis, goal in ((0, goal_x), (1, goal_y)):
        at = OFFSET + 2 * swing + axis
        distance = abs(goal - s[at])
        rate = min(g[STEP_RATE] * dt, distance * dt / left)
        s[at] = _toward(s[at], goal, rate)
    if early > g[EARLY_LANDING]:
        s[LOWERING + swing] = 1.0
    if s[LOWERING + swing] > 0.0:
        s[HEIGHT + swing] -= g[EARLY_LANDING_RATE] * dt


class Stabilizer:
    """The law with its own blocks, one period at a time (for tests and tools; the balance loop runs
    the compiled functions on its buffer). Outputs are views into the state."""

    def __init__(self, gains: StabilizerGains, period_s: float):
        self.gains = gains
        self.dt = period_s
        self._gains = gains.block(period_s)
        self.state = np.zeros(STATE.size)
        self._measured = np.zeros(MEASURED.size)
        self._row = np.zeros((1, ROW.size))
        view = STATE.view
        self.ankle_torque_Nm = view(self.state, ANKLE_TORQUE, 2, 2)
        self.sole_offset_m = view(self.state, SOLE_OFFSET, 2, 3)
        self.offset_m = view(self.state, OFFSET, 2, 2)
        self.height_m = view(self.state, HEIGHT, 2)
        self.dcm_error_m = view(self.state, DCM_ERROR, 2)
        self.reset()

    @property
    def leg_difference_m(self) -> float:
        return float(self.state[LEG_DIFFERENCE])

    @property
    def landed(self) -> tuple[bool, bool]:
        """Each swinging foot met the ground early and is held where it met it."""
        return bool(self.state[LANDED]), bool(self.state[LANDED + 1])

    @property
    def wanted_right_share(self) -> float:
        """The load split the law wants: the right foot's share of the weight."""
        return float(self.state[WANTED_RIGHT_SHARE])

    @property
    def both_down(self) -> bool:
        """Both feet are planned down or have landed (the load split applies)."""
        return bool(self.state[BOTH_DOWN])

    @property
    def lowering(self) -> tuple[bool, bool]:
        """Each swinging foot is being put down early (stepping)."""
        return bool(self.state[LOWERING]), bool(self.state[LOWERING + 1])

    def reset(self) -> None:
        reset(self.state)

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
        """One period (the measured fields of `MEASURED`, in their units, and the plan's row)."""
        m = self._measured
        for offset, value in (
            (COM_IN_SOLE, com_in_sole_m),
            (COM_RATE_IN_SOLE, com_rate_in_sole_m_s),
            (SOLE_YAW_IN_LEVEL, sole_yaw_in_level_rad),
            (RIGHT_FROM_LEFT, right_sole_from_left_m),
            (FORCE, force_N),
            (IN_CONTACT, np.asarray(in_contact, dtype=float)),
        ):
            flat = np.ravel(value)
            m[offset : offset + flat.size] = flat
        self._row[0] = plan.packed()
        update(self._gains, self.state, m, self._row, 0)


@dataclass(frozen=True)
class PlanRow:
    """One row of the plan the stabilizer reads, as arrays (`packed` gives the `ROW` block)."""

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

    def packed(self) -> np.ndarray:
        return pack_rows(1, {f.name: np.asarray(getattr(self, f.name))[None] for f in fields(self)})[0]
