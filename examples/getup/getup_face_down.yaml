# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# DRAFT, does not stand up (docs/getup.md, "Why TULip does not get up yet"). Knees under the chest,
# then the legs straight: the stoop (legs straight, torso folded over them at the hips' -135 deg,
# hands on the floor just in front of the feet), the one posture of TULip found with its CoM over the
# soles while another part touches the floor. In MuJoCo (PD alone) the knees come under the chest and
# the straightening legs lift the hips to 0.53 m, but the feet stay where the knees put them, 0.57 m
# behind the head on the floor (legs leaning back 35-40 deg where the stoop has 15): the
# CoM is 0.36 m in front of the feet, head and hands carry 44 % of the weight, the hips stop at
# -117 to -125 deg at their torque limit instead of pulling head and feet together, and
# lifting the torso lays the robot on its chest again. gaitlab check: joint_velocity_limits 1.31 (knee,
# legs straight), joint_torque 1.97 (head pitch carrying the head), contact_support 0.062,
# contact_geometry 0.30 m; the runtime refuses the table.
robot: tulip
motion: keyframes
name: getup_face_down
description: Get up from lying face down through a stoop (draft; does not stand up in MuJoCo).
starts_from: face_down
keyframes:
  - name: lying
    torso_rpy_deg: [0, 90, 0]
    contacts: [torso, left_foot, right_foot]
  - name: knees under the chest
    duration_s: 1.5
    symmetric_deg: {hip_pitch: -135, knee: 150, ankle_pitch: 0, shoulder_pitch: 0}
    torso_rpy_deg: [0, 110, 0]
    contacts: [torso, head, left_shank, right_shank]
  - name: legs straight
    duration_s: 0.6
    symmetric_deg: {hip_pitch: -135, knee: 0, ankle_pitch: 15, shoulder_pitch: -60}
    torso_rpy_deg: [0, 120, 0]
    contacts: [head, left_foot, right_foot]
  - name: lift the torso
    duration_s: 2.0
    symmetric_deg: {hip_pitch: -90, knee: 40, ankle_pitch: -10, shoulder_pitch: -60}
    torso_rpy_deg: [0, 60, 0]
    contacts: [left_foot, right_foot]
  - name: standing
    duration_s: 2.0
    symmetric_deg: {hip_pitch: -15, knee: 30, ankle_pitch: -15, shoulder_pitch: 0}
    torso_rpy_deg: [0, 0, 0]
