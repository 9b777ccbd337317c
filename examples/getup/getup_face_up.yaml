# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# DRAFT, fails its checks (docs/getup.md, "Why TULip does not get up yet"): the straight-leg sit-up
# rises in MuJoCo, but from sitting the CoM cannot reach the feet without a dynamic rock, which the
# quasi-static contact model refuses (contact_support, joint_torque of the hips; the runtime refuses
# the table for its static hip torque), and which tips the robot back in MuJoCo.
robot: tulip
motion: keyframes
name: getup_face_up
description: Get up from lying face up (draft; fails joint_torque, contact_support, contact_geometry).
starts_from: face_up
keyframes:
  - name: lying
    torso_rpy_deg: [0, -90, 0]
    contacts: [torso, left_foot, right_foot]
  - name: sit up
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -90, shoulder_pitch: -90}
    torso_rpy_deg: [0, 0, 0]
    contacts: [left_thigh, right_thigh, left_shank, right_shank, left_foot, right_foot]
  - name: feet in
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -100, knee: 129, ankle_pitch: -60, shoulder_pitch: -120}
    torso_rpy_deg: [0, 30, 0]
    contacts: [left_foot, right_foot]
  - name: standing
    duration_s: 2.0
    symmetric_deg: {hip_pitch: -15, knee: 30, ankle_pitch: -15, shoulder_pitch: 0}
    torso_rpy_deg: [0, 0, 0]
