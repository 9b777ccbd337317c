# yaml-language-server: $schema=../../../docs/schemas/phase-file.schema.json
# Dynamic version of step_diagonal_left.yaml, the same displacement (runtime/soccer/strategy.py picks tables by what
# they do): the CoM planned from a ZMP reference, starts and ends in the standing posture.
robot: tulip
description: Dynamic 6 cm step diagonally forward to the left at 45 deg (2 swings, 0.06 m).
stability: dynamic
walk:
  steps: 2
  step_length_m: 0.06
  direction_deg: 45
  turn_deg: 0
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.4
  double_support_fraction: 0.06
  durations_s: {initial: 0.4, final: 0.4}
