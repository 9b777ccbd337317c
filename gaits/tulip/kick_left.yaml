# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# The right-foot kick mirrored left <-> right (same variables as kick_right.yaml).
robot: tulip
ik_gains: {position_per_s: 150, orientation_per_s: 150}   # the fast kick phase needs tighter CLIK feedback
description: Kick with the left foot (kick_right mirrored).
mirror: true
kick:
  foot: right
  backswing_m: 0.08
  reach_m: 0.20
  lift_height_m: 0.05
  kick_height_m: 0.04
  com_height_m: 0.62
  durations_s: {initial: 1.0, backswing: 1.0, kick: 0.35, retract: 0.6, place: 0.6, final: 1.0}
