# yaml-language-server: $schema=../../docs/schemas/keyframes.schema.json
# From lying on a side onto the front: both arms and both legs swing forward, which carries the CoM
# in front of the lower shoulder and hip, so the robot tips onto its chest; then it lies flat.
# Rolls onto the front in MuJoCo; fails contact_geometry (6.6 cm) while reaching forward: the torso
# is declared bearing weight before it has come down to the floor (docs/getup.md).
# Keyframes written for the left side down (torso roll -90 deg); on the right side the same joint
# motion tips it the same way (the robot is symmetric), so one table serves both sides.
robot: tulip
motion: keyframes
name: roll_side_to_front
description: Roll from either side onto the front, the first step of getting up from a side.
starts_from: side
keyframes:
  - name: lying on the side
    torso_rpy_deg: [-85, 0, 0]
    contacts: [left_arm, left_shank, left_foot]
  - name: reach forward
    duration_s: 1.5
    symmetric_deg: {shoulder_pitch: -100, hip_pitch: -70, knee: 40}
    torso_rpy_deg: [-85, 0, 0]
    contacts: [left_arm, torso, left_thigh, left_shank, left_foot]
  - name: on the front
    duration_s: 1.0
    symmetric_deg: {shoulder_pitch: 0, hip_pitch: 0, knee: 0}
    torso_rpy_deg: [0, 91, 0]
    tips: true
    contacts: [torso, left_thigh, right_thigh, left_shank, right_shank]
  - name: lying flat
    duration_s: 1.0
    symmetric_deg: {shoulder_pitch: 0, hip_pitch: 0, knee: 0}
    torso_rpy_deg: [0, 91, 0]
    contacts: [torso, left_foot, right_foot]
