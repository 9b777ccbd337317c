# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# The soles come within step_width_m − step_length_m (11 cm) of each other.
robot: tulip
description: Dynamic side steps to the right, 4 swings of 6.7 cm (0.20 m).
stability: dynamic
walk:
  steps: 4
  step_length_m: 0.0667
  direction_deg: -90
  lift_height_m: 0.03
  com_height_m: 0.61
  step_period_s: 0.45
  double_support_fraction: 0.1
  durations_s: {initial: 0.5, final: 0.5}
