# yaml-language-server: $schema=../../../docs/schemas/phase-file.schema.json
# Dynamic version of turn_left_15.yaml, the same displacement (runtime/soccer/strategy.py picks tables by what
# they do): the CoM planned from a ZMP reference, starts and ends in the standing posture.
robot: tulip
description: Dynamic point turn of 15 deg to the left, 3 swings of 7.5 deg each step (0.26 rad in all).
stability: dynamic
walk:
  steps: 3
  step_length_m: 0
  direction_deg: 0
  turn_deg: 7.5
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.4
  double_support_fraction: 0.06
  durations_s: {initial: 0.4, final: 0.4}
