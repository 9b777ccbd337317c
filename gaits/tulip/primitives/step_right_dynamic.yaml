# yaml-language-server: $schema=../../../docs/schemas/phase-file.schema.json
# Dynamic version of step_right.yaml, the same displacement (runtime/soccer/strategy.py picks tables by what
# they do): the CoM planned from a ZMP reference, starts and ends in the standing posture.
robot: tulip
description: Dynamic side step to the right, 3 swings of 4 cm (0.08 m); the right foot leads.
stability: dynamic
walk:
  steps: 3
  step_length_m: 0.04
  direction_deg: -90
  turn_deg: 0
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.4
  double_support_fraction: 0.1
  durations_s: {initial: 0.4, final: 0.4}
