"""The balance loop's preallocated buffers (`runtime.balance.loop`): the layout of `work`, one block
per part (the stabilizer's gains, state and inputs, the attitude estimator, the contact detector, the
stuck sensor counters, the measured and planned kinematics, the loop's own fields, the load transfer,
the torque observer, the load estimate, the sole tilt), and the rows of the per-joint array."""

from __future__ import annotations

from controllers.compiled import Layout
from controllers.load_transfer import LOAD_TRANSFER
from controllers.stabilizer import GAINS, MEASURED, STATE
from controllers.torque_observer import TORQUE_SCALE
from runtime.balance.contact_estimate import CONTACT_ESTIMATE
from runtime.balance.estimation import ATTITUDE, CONTACTS
from runtime.balance.kinematics import KINEMATICS
from runtime.balance.sole_tilt import SOLE_TILT
from runtime.balance.stuck_sensors import STUCK

LOOP = Layout()
"""The loop's own block."""
TILT = LOOP.add(3, 3)
"""Ry(pitch) Rx(roll) of the estimated attitude."""
SWING_TWIST = LOOP.add(2, 6)
"""Each foot's last correction keeping it where planned relative to the stance sole."""
SWING_HOLD = LOOP.add(2)
TWIST = LOOP.add(6)
SOLVE = LOOP.add(6, 7)
"""Scratch of the 6×6 solves."""
SOLE_FORCE = LOOP.add(3)
"""Scratch: the load transfer's extra ground force on a sole, in B [N]."""
LEG_TORQUE = LOOP.add(6)
"""Scratch: the leg torques of that force [N·m]."""
FADE = LOOP.add()
"""Share of the corrections (and of the compliant gains) applied, 1 → 0 after a fault."""
FAULTED = LOOP.add()
PERIOD = LOOP.add()
FAULT_FADE = LOOP.add()
MAX_FORCE = LOOP.add()
MAX_RATE = LOOP.add()
FAULT_AT = LOOP.add()
"""The reading `sensor_fault` found out of range: 0–7 the corner forces, 8–10 the gyro, 11–13 the
accelerometer, 14 on the joint angles."""
LEG = LOOP.add(2, 6)
"""Robot joint index of each leg joint, hip yaw to ankle roll."""
ANKLE = LOOP.add(2, 2)
"""Robot joint index of each ankle's pitch and roll joint."""

WORK = Layout()
"""The loop's buffer: one block per part."""
GAINS_AT, GAINS_END = WORK.add(GAINS.size), WORK.size
STATE_AT, STATE_END = WORK.add(STATE.size), WORK.size
MEASURED_AT, MEASURED_END = WORK.add(MEASURED.size), WORK.size
ATTITUDE_AT, ATTITUDE_END = WORK.add(ATTITUDE.size), WORK.size
CONTACTS_AT, CONTACTS_END = WORK.add(CONTACTS.size), WORK.size
STUCK_AT, STUCK_END = WORK.add(STUCK.size), WORK.size
KINEMATICS_AT, KINEMATICS_END = WORK.add(KINEMATICS.size), WORK.size
PLANNED_AT, PLANNED_END = WORK.add(KINEMATICS.size), WORK.size
LOOP_AT, LOOP_END = WORK.add(LOOP.size), WORK.size
LOAD_TRANSFER_AT, LOAD_TRANSFER_END = WORK.add(LOAD_TRANSFER.size), WORK.size
TORQUE_SCALE_AT, TORQUE_SCALE_END = WORK.add(TORQUE_SCALE.size), WORK.size
CONTACT_ESTIMATE_AT, CONTACT_ESTIMATE_END = WORK.add(CONTACT_ESTIMATE.size), WORK.size
SOLE_TILT_AT, SOLE_TILT_END = WORK.add(SOLE_TILT.size), WORK.size

JOINT_ROWS = Layout()
"""Rows of the per-joint array (robot joint order)."""
KP = JOINT_ROWS.add()
KD = JOINT_ROWS.add()
COMPLIANT_KP = JOINT_ROWS.add()
COMPLIANT_KD = JOINT_ROWS.add()
STIFF_KP = JOINT_ROWS.add()
STIFF_KD = JOINT_ROWS.add()
FRICTION = JOINT_ROWS.add()
DELTA_Q = JOINT_ROWS.add()
"""The last corrections of q_d [rad]."""
DELTA_TAU = JOINT_ROWS.add()
"""The last corrections of the feed-forward [N·m]."""
TORQUE_LIMIT = JOINT_ROWS.add()
"""Each joint's torque limit [N·m]."""
