# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# Backwards the CoM peaks a fifth of a step before mid-stance (the knee is loaded the other way round).
robot: tulip
description: Dynamic walk backward, 8 swings of 15 cm (1.05 m) at 0.5 s per step.
stability: dynamic
dynamic: {com_bounce_m: 0.015, com_bounce_phase: -0.2}
walk:
  steps: 8
  step_length_m: 0.15
  direction_deg: 180
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.5
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
