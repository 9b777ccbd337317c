# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# DRAFT, fails its checks (docs/getup.md, "Why TULip does not get up yet"): the arms cannot lift the
# chest (shoulder pitch 3.8x its torque limit) and no posture has the hands on the floor with the CoM
# over the feet, so the move from hands to feet is a fall forward or back.
robot: tulip
motion: keyframes
name: getup_face_down
description: Get up from lying face down (draft; fails joint_torque and contact_support).
starts_from: face_down
keyframes:
  - name: lying
    torso_rpy_deg: [0, 90, 0]
    contacts: [torso, left_thigh, right_thigh, left_shank, right_shank]
  - name: chest up
    duration_s: 1.0
    symmetric_deg: {hip_pitch: 30, shoulder_pitch: -60}
    torso_rpy_deg: [0, 60, 0]
    contacts: [left_arm, right_arm, left_thigh, right_thigh, left_shank, right_shank]
  - name: squat
    duration_s: 2.0
    symmetric_deg: {hip_pitch: -100, knee: 129, ankle_pitch: -50, shoulder_pitch: -60}
    torso_rpy_deg: [0, 30, 0]
    contacts: [left_foot, right_foot]
  - name: standing
    duration_s: 2.0
    symmetric_deg: {hip_pitch: -15, knee: 30, ankle_pitch: -15, shoulder_pitch: 0}
    torso_rpy_deg: [0, 0, 0]
