# yaml-language-server: $schema=../../../docs/schemas/phase-file.schema.json
# Short primitive for the approach to the ball (runtime/soccer/strategy.py): starts and ends in the standing posture.
robot: tulip
description: Dynamic walk of three 10 cm steps forward (4 swings, 0.30 m).
stability: dynamic
dynamic: {com_bounce_m: 0.02, com_bounce_phase: 0.2}   # the bounce eases the stance knee at 0.45 s steps
walk:
  steps: 4
  step_length_m: 0.10
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.45
  double_support_fraction: 0.06
  durations_s: {initial: 0.4, final: 0.4}
