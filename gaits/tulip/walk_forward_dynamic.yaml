# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# The fastest walk forward found that plays in MuJoCo open loop (PD + inverse-dynamics feed-forward)
# with no joint above 90 % of its torque limit: 3.22 m in 8.17 s (0.39 m/s mean, start and stop included).
robot: tulip
description: Dynamic walk forward, 15 swings of 23 cm (3.22 m) at 0.48 s per step.
stability: dynamic
dynamic: {com_bounce_m: 0.025, com_bounce_phase: 0.25}
walk:
  steps: 15
  step_length_m: 0.23
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.48
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
