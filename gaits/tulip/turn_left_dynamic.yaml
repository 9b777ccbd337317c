# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
robot: tulip
description: Dynamic point turn to the left, 4 swings of 30 deg (90 deg in all).
stability: dynamic
walk:
  steps: 4
  turn_deg: 30
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.5
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
