# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
robot: tulip
description: Dynamic diagonal walk to the left, 6 swings of 10 cm (0.35 m forward, 0.35 m sideways).
stability: dynamic
walk:
  steps: 6
  step_length_m: 0.10
  direction_deg: 45
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.5
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
