# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# DRAFT, fails its checks (docs/getup.md, "Why TULip does not get up yet"): the knees come under the
# hips within the motors, but no posture of TULip has its chest, hands or knees on the floor with the
# CoM over its feet, so the move "onto the feet" is a fall that these quasi-static keyframes cannot
# plan (joint_torque 1.27 of the hip pitch, contact_support, contact_geometry); the runtime refuses
# the table for its static hip torque.
robot: tulip
motion: keyframes
name: getup_face_down
description: Get up from lying face down (draft; fails joint_torque, contact_support, contact_geometry moving onto the feet).
starts_from: face_down
keyframes:
  - name: lying
    torso_rpy_deg: [0, 91, 0]
    contacts: [torso, left_foot, right_foot]
  - name: knees under
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -100, knee: 129, ankle_pitch: 44}
    torso_rpy_deg: [0, 115, 0]
    contacts: [torso, head, left_thigh, right_thigh, left_shank, right_shank]
  - name: onto the feet
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -100, knee: 125, ankle_pitch: -60, shoulder_pitch: -60}
    torso_rpy_deg: [0, 30, 0]
    contacts: [left_foot, right_foot]
  - name: standing
    duration_s: 2.5
    symmetric_deg: {hip_pitch: -15, knee: 30, ankle_pitch: -15, shoulder_pitch: 0}
    torso_rpy_deg: [0, 0, 0]
