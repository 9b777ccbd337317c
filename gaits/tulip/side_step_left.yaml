# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
robot: tulip
description: Side steps to the left, 6 swings of 4 cm (0.20 m); the left foot leads.
walk:
  steps: 6
  step_length_m: 0.04
  direction_deg: 90
  lift_height_m: 0.04
  com_height_m: 0.62
  torso_roll_deg: 4        # over the stance foot: the stance hip roll planned at 70 % of its limit, not 79 %
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.8, final: 1.5}
