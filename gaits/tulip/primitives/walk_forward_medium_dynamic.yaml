# yaml-language-server: $schema=../../../docs/schemas/phase-file.schema.json
# A dynamic walk of about a metre for the approach to the ball (runtime/soccer/strategy.py): between
# walk_forward_short (0.3 m) and walk_forward (3.2 m), which overshoots most targets on the field.
# No static version: gaitlab/episodes.py uses it when its table is there. Starts and ends standing.
robot: tulip
description: Dynamic walk of five 20 cm steps forward (6 swings, 1.0 m).
stability: dynamic
dynamic: {com_bounce_m: 0.025, com_bounce_phase: 0.25}
walk:
  steps: 6
  step_length_m: 0.20
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.48
  double_support_fraction: 0.06
  durations_s: {initial: 0.4, final: 0.4}
