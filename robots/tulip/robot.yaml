# yaml-language-server: $schema=../../docs/schemas/robot.schema.json
# TULip, Tech United Eindhoven adult-size humanoid (2012). README.md beside this file says how every
# number was derived. Lengths [m], torques [N·m], currents [A], inertias [kg·m²], angles [deg].
name: tulip
urdf: tulip.urdf
base_link: torso

imu:
  frame: imu
  description: XSens MTi in the torso (orientation, acceleration, angular velocity, magnetic field)

cameras:
  - frame: left_camera
    description: BlackFin camera board, left of the stereo pair (baseline 0.07 m)
  - frame: right_camera
    description: BlackFin camera board, right of the stereo pair

feet:
  left:
    link: left_foot
    sole_frame: left_sole
    # Tekscan Flexiforce sensors under the four corners, counter-clockwise from front-left.
    contact_corners_in_sole_m: [[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05], [0.10, -0.05]]
    collision_box_height_m: 0.03
  right:
    link: right_foot
    sole_frame: right_sole
    contact_corners_in_sole_m: [[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05], [0.10, -0.05]]
    collision_box_height_m: 0.03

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

# Joint order of the robot: left leg, right leg, arms, head. The four 90 W RE 35 drive the knees and
# the hip rolls, the joints with the largest static load in single support (README.md, "Motors").
joints:
  left_hip_yaw: {motor: RE30_60W, gear_ratio: 66, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  left_hip_roll: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  left_hip_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  left_knee: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  left_ankle_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  left_ankle_roll: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  right_hip_yaw: {motor: RE30_60W, gear_ratio: 66, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  right_hip_roll: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  right_hip_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  right_knee: {motor: RE35_90W, gear_ratio: 111, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  right_ankle_pitch: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  right_ankle_roll: {motor: RE30_60W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.5, friction_Nm: 0.3, kp_Nm_per_rad: 2000, kd_Nms_per_rad: 20}
  left_shoulder_pitch: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1, kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}
  right_shoulder_pitch: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1, kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}
  head_yaw: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1, kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}
  head_pitch: {motor: RE25_20W, gear_ratio: 100, gear_efficiency: 0.75, damping_Nms_per_rad: 0.2, friction_Nm: 0.1, kp_Nm_per_rad: 60, kd_Nms_per_rad: 1.5}

# Nominal standing posture: knees bent 30 deg (away from the straight-knee singularity), hip and
# ankle pitch share the bend so that the torso stays upright and the soles flat.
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

# Friction a dynamic gait may rely on (README.md, "Ground contact"): below the simulated floor's 1.0.
ground_friction_coefficient: 0.6

# Balance stabilizer (docs/balance.md; schema: runtime/robot/stabilizer_config.py). While it runs the
# leg joints play with compliant gains kp = I ω², kd = 2 ζ I ω (I = 1/(M⁻¹)_ii of the hanging leg)
# and the table's inverse-dynamics feed-forward; the gains above are the open-loop (and fallback) ones.
stabilizer:
  joint_bandwidth_rad_s: 45
  joint_damping_ratio: 0.4
  zmp_gain: 3.0
  cop_margin_m: 0.01
  force_difference_m_per_N_s: 0.0003
  force_difference_leak_s: 1.0
  max_leg_difference_m: 0.04
  touchdown_force_N: 40
  liftoff_force_N: 15
  reach_rate_m_s: 0.1
  max_reach_m: 0.03
  reach_leak_s: 1.0
  step_allowance_m: [0.05, 0.03]
  max_step_m: [0.15, 0.10]
  step_recovery: 0.5
  step_rate_m_s: 1.0
  min_step_width_m: 0.12
  early_landing_m: 0.05
  early_landing_rate_m_s: 0.3
  load_force_gain: 1.0
  load_force_time_constant_s: 0.03
  trusted_load_share: 0.7
  torque_scale_time_constant_s: 0.5
  torque_scale_range: [0.5, 1.0]
  torque_scale_hold_dcm_error_m: 0.02
  blind_load_margin_N: 60
  load_estimate_time_constant_s: 0.01
  sole_tilt_time_constant_s: 0.05
  max_sole_tilt_rad: 0.15
  sole_tilt_deadband_rad: 0.035
  attitude_kp_rad_s: 1.0
  attitude_ki_rad_s2: 0.3
  max_sensor_force_N: 900
  max_tilt_rate_rad_s: 20
  fault_fade_s: 0.2
