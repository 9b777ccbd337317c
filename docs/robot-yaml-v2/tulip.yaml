# yaml-language-server: $schema=../schemas/robot-v2.schema.json
# TULip's robots/tulip/robot.yaml written in version 2 (docs/robots.md): the same numbers, mapped to
# the URDF's own names. A test resolves it against tulip.urdf and compares every per-joint table
# with today's loader (tests/test_description_v2.py). urdf is relative to this file's robot folder.
version: 2
name: tulip
urdf: tulip.urdf
base_link: torso

legs:
  left: {hip_yaw: left_hip_yaw, hip_roll: left_hip_roll, hip_pitch: left_hip_pitch, knee: left_knee, ankle_pitch: left_ankle_pitch, ankle_roll: left_ankle_roll}
  right: {hip_yaw: right_hip_yaw, hip_roll: right_hip_roll, hip_pitch: right_hip_pitch, knee: right_knee, ankle_pitch: right_ankle_pitch, ankle_roll: right_ankle_roll}

feet:
  left:
    link: left_foot
    sole: {frame: left_sole}
    # Tekscan Flexiforce sensors under the four corners, counter-clockwise from front-left.
    contact_corners_in_sole_m: [[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05], [0.10, -0.05]]
    collision_box_height_m: 0.03
  right:
    link: right_foot
    sole: {frame: right_sole}
    contact_corners_in_sole_m: [[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05], [0.10, -0.05]]
    collision_box_height_m: 0.03

arms: {left: [left_shoulder_pitch], right: [right_shoulder_pitch]}
head: {yaw: head_yaw, pitch: head_pitch}

imu:
  frame: imu
  description: XSens MTi in the torso (orientation, acceleration, angular velocity, magnetic field)

cameras:
  - frame: left_camera
    description: BlackFin camera board, left of the stereo pair (baseline 0.07 m)
  - frame: right_camera
    description: BlackFin camera board, right of the stereo pair

motors:
  RE35_90W:
    description: maxon RE 35, 90 W, graphite brushes, 24 V winding
    torque_constant_Nm_per_A: 0.0302
    nominal_torque_Nm: 0.0968
    no_load_speed_rpm: 7070
    rotor_inertia_kgm2: 6.79e-6
    peak_current_A: 16
  RE30_60W:
    description: maxon RE 30, 60 W, graphite brushes, 24 V winding
    torque_constant_Nm_per_A: 0.0259
    nominal_torque_Nm: 0.0850
    no_load_speed_rpm: 8810
    rotor_inertia_kgm2: 3.35e-6
    peak_current_A: 16
  RE25_20W:
    description: small drive of the arms and head (not published; assumed maxon RE 25, 20 W, 24 V)
    torque_constant_Nm_per_A: 0.0216
    nominal_torque_Nm: 0.0280
    no_load_speed_rpm: 10300
    rotor_inertia_kgm2: 1.08e-6
    peak_current_A: 6

encoders:
  motor_counts_per_rev: 2000     # HEDS-5540, 500 lines, quadrature
  joint_counts_per_rev: 20000    # Scancon 2RMHF, 5000 lines, quadrature

drives:
  left_hip_yaw: {motor: RE30_60W, gear_ratio: 66, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  left_hip_roll: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  left_hip_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  left_knee: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  left_ankle_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  left_ankle_roll: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  right_hip_yaw: {motor: RE30_60W, gear_ratio: 66, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  right_hip_roll: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  right_hip_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  right_knee: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  right_ankle_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  right_ankle_roll: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3}
  left_shoulder_pitch: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1}
  right_shoulder_pitch: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1}
  head_yaw: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1}
  head_pitch: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1}

# Today's hand-set gains, kept (docs/robots.md shows what the default rule would give instead).
gains:
  overrides:
    left_hip_yaw: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    left_hip_roll: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    left_hip_pitch: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    left_knee: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    left_ankle_pitch: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    left_ankle_roll: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    right_hip_yaw: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    right_hip_roll: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    right_hip_pitch: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    right_knee: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    right_ankle_pitch: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    right_ankle_roll: {kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
    left_shoulder_pitch: {kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}
    right_shoulder_pitch: {kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}
    head_yaw: {kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}
    head_pitch: {kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}

standing_posture_deg:
  left_hip_pitch: -15
  left_knee: 30
  left_ankle_pitch: -15
  right_hip_pitch: -15
  right_knee: 30
  right_ankle_pitch: -15

required_static_margin_m: 0.01

# ZMP margin a static gait's plan must keep (docs/robots.md). Not the 20 mm default, which the default
# gains are designed against: TULip has its own gains, and its kicks (0.20 m reach) keep 8.6 mm and
# play in MuJoCo without a fall with the inverse dynamics fed forward (docs/soccer.md).
required_zmp_margin_m: 0.008

# Friction a dynamic gait may rely on (robots/tulip/README.md, "Ground contact").
ground_friction_coefficient: 0.6
