# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# DRAFT, does not stand up (docs/getup.md, "Why TULip does not get up yet"). Sit up with straight legs,
# put the hands on the floor behind the hips, pull the heels to the buttocks, then rise onto the feet
# with the hands behind for support. In MuJoCo (PD alone) it sits up (torso 4 deg from vertical), pulls
# the feet in and lifts the pelvis to 0.23 m with 64 % of the weight on the feet, but it rests on its
# heels, the whole body turned 47 deg back: with the ankles at their -60 deg limit the shanks cannot
# come over the feet, and the 9.7 N m shoulders cannot push the CoM forward; when the hips flex the
# robot sits down on its hands and falls back. gaitlab check: joint_torque 1.54 (shoulder, hands
# behind), contact_geometry 0.37 m; the runtime refuses the table.
robot: tulip
motion: keyframes
name: getup_face_up
description: Get up from lying face up with the hands behind (draft; does not stand up in MuJoCo).
starts_from: face_up
keyframes:
  - name: lying
    torso_rpy_deg: [0, -90, 0]
    contacts: [torso, left_foot, right_foot]
  - name: sit up
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -90, shoulder_pitch: -90}
    torso_rpy_deg: [0, 0, 0]
    contacts: [torso, left_thigh, right_thigh, left_shank, right_shank, left_foot, right_foot]
  - name: arms back
    duration_s: 1.0
    symmetric_deg: {hip_pitch: -90, shoulder_pitch: 35}
  - name: feet in, hands behind
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -135, knee: 150, ankle_pitch: 10, shoulder_pitch: 35}
    torso_rpy_deg: [0, -30, 0]
    contacts: [torso, left_arm, right_arm, left_foot, right_foot]
  - name: onto the feet
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -90, knee: 150, ankle_pitch: -60, shoulder_pitch: 60}
    torso_rpy_deg: [0, 0, 0]
    contacts: [left_arm, right_arm, left_foot, right_foot]
  - name: squat
    duration_s: 2.0
    symmetric_deg: {hip_pitch: -120, knee: 150, ankle_pitch: -60, shoulder_pitch: -30}
    torso_rpy_deg: [0, 30, 0]
    contacts: [left_foot, right_foot]
  - name: standing
    duration_s: 2.5
    symmetric_deg: {hip_pitch: -15, knee: 30, ankle_pitch: -15, shoulder_pitch: 0}
    torso_rpy_deg: [0, 0, 0]
