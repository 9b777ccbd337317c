# yaml-language-server: $schema=../../docs/schemas/robot-v2.schema.json
# kestrel: written by `gaitlab robot init kestrel.urdf` from the URDF alone. Lengths [m], angles [deg],
# inertias [kg·m²]. docs/robots.md says what every key means and how the defaults are derived.
#
# TO FILL IN (robot init could not decide these):
#  - gains: leg_l5 needs kp ≥ 364 N·m/rad to carry its load but moves only 0.000876 kg·m² (no armature known): fill in drives.leg_l5.armature_kgm2 (or default_drive) from the actuator's data
#  - gains: leg_l6 needs kp ≥ 364 N·m/rad to carry its load but moves only 0.000402 kg·m² (no armature known): fill in drives.leg_l6.armature_kgm2 (or default_drive) from the actuator's data
#  - gains: leg_r5 needs kp ≥ 364 N·m/rad to carry its load but moves only 0.000876 kg·m² (no armature known): fill in drives.leg_r5.armature_kgm2 (or default_drive) from the actuator's data
#  - gains: leg_r6 needs kp ≥ 364 N·m/rad to carry its load but moves only 0.000402 kg·m² (no armature known): fill in drives.leg_r6.armature_kgm2 (or default_drive) from the actuator's data
#
# Found:
#  - left leg: leg_l1, leg_l2, leg_l3, leg_l4, leg_l5, leg_l6 from pelvis to foot_l; hip order pitch–roll–yaw
#  - right leg: leg_r1, leg_r2, leg_r3, leg_r4, leg_r5, leg_r6 from pelvis to foot_r; hip order pitch–roll–yaw
#  - frames (no mass or no rotational inertia): base_link, imu_link, camera_link, camera_optical_frame, ft_sensor_l, ft_sensor_r

version: 2
name: kestrel
urdf: kestrel.urdf
base_link: base_link

legs:
  left:  # hip order in the URDF: pitch–roll–yaw
    hip_yaw: leg_l3
    hip_roll: leg_l2
    hip_pitch: leg_l1
    knee: leg_l4
    ankle_pitch: leg_l5
    ankle_roll: leg_l6
  right:  # hip order in the URDF: pitch–roll–yaw
    hip_yaw: leg_r3
    hip_roll: leg_r2
    hip_pitch: leg_r1
    knee: leg_r4
    ankle_pitch: leg_r5
    ankle_roll: leg_r6

feet:
  left:
    link: foot_l
    # sole: the lowest face of link[foot_l].collision[0].geometry, level at q = 0
    sole: {link: foot_l, xyz_m: [0.015, 0, -0.04], rpy_deg: [0, 0, 0]}
    # the footprint's rectangle, shrunk to 0.942 to lie inside the footprint:
    # [0.075329, 0.0423725] ... (front-left first, counter-clockwise)
    contact_corners_in_sole_m: from_collision
    collision_box_height_m: 0.02
  right:
    link: foot_r
    # sole: the lowest face of link[foot_r].collision[0].geometry, level at q = 0
    sole: {link: foot_r, xyz_m: [0.015, 0, -0.04], rpy_deg: [0, 0, 0]}
    # the footprint's rectangle, shrunk to 0.942 to lie inside the footprint:
    # [0.075329, 0.0423725] ... (front-left first, counter-clockwise)
    contact_corners_in_sole_m: from_collision
    collision_box_height_m: 0.02

arms:  # from the shoulder out
  left: [arm_l1, arm_l2, arm_l3]
  right: [arm_r1, arm_r2, arm_r3]
head:
  yaw: head_pan
  pitch: head_tilt
# Further moving joints (waist, fingers): held at the standing posture by PD. Move one to
# locked_joints to make it rigid in every model instead.
other_joints: [waist]
locked_joints: []

imu:
  frame: imu_link  # mounted rpy [-180, 0, 90] deg in the base link: taken from the URDF
cameras:
  - {frame: camera_link, convention: body}
  - {frame: camera_optical_frame, convention: optical}

# No motors: limits come from the URDF's effort and velocity. Armature (reflected rotor inertia)
# is not in a URDF: 0 until filled in, and the default gains depend on it (docs/robots.md).
default_drive: {armature_kgm2: 0.045}  # filled in: robots/kestrel/README.md, "Actuators"

# Default gains (docs/robots.md) at the standing posture with the armature above; override a joint
# with gains: {overrides: {JOINT: {kp_Nm_per_rad: .., kd_Nms_per_rad: ..}}}.
#   joint                  I [kg·m²]  K_g [N·m/rad]  kp [N·m/rad]  kd [N·m·s/rad]
#   leg_l3                  0.006535        0.3611         16.34         0.6535
#   leg_l2                    0.1114         5.602         278.6          11.14
#   leg_l1                    0.1437         3.874         359.1          14.37
#   leg_l4                   0.02613         19.22         211.4            4.7
#   leg_l5                 0.0008763         33.13         43.27         0.3894  CAPPED
#   leg_l6                 0.0004021         33.13         19.86         0.1787  CAPPED
#   leg_r3                  0.006535        0.3611         16.34         0.6535
#   leg_r2                    0.1114         5.602         278.6          11.14
#   leg_r1                    0.1437         3.874         359.1          14.37
#   leg_r4                   0.02613         19.22         211.4            4.7
#   leg_r5                 0.0008763         33.13         43.27         0.3894  CAPPED
#   leg_r6                 0.0004021         33.13         19.86         0.1787  CAPPED
#   arm_l1                  0.006359       -0.3899          15.9         0.6359
#   arm_l2                  0.006347       -0.3899         15.87         0.6347
#   arm_l3                 0.0008603      -0.09565         2.151        0.08603
#   arm_r1                  0.006359       -0.3899          15.9         0.6359
#   arm_r2                  0.006347       -0.3899         15.87         0.6347
#   arm_r3                 0.0008603      -0.09565         2.151        0.08603
#   head_pan               0.0006642            -0          1.66        0.06642
#   head_tilt               0.001273        0.1668         3.183         0.1273
#   waist                    0.01892            -0          47.3          1.892
gains: {control_period_s: 0.001, bandwidth_rad_s: 50, damping_ratio: 1}

# Standing posture: soles flat, torso upright (knees bent, hip and ankle pitch sharing the bend; `robot init --com-height-m` solves it with the IK for a CoM height).
standing_posture_deg:
  leg_l1: -15
  leg_l4: 30
  leg_l5: -15
  leg_r1: -15
  leg_r4: 30
  leg_r5: -15

required_static_margin_m: 0.01
