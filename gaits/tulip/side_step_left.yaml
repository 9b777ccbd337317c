# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
robot: tulip
max_torque_fraction: 0.7   # the motors at x0.7 still deliver the plan (docs/balance.md)
description: Side steps to the left, 6 swings of 4 cm (0.20 m); the left foot leads.
walk:
  steps: 6
  step_length_m: 0.04
  direction_deg: 90
  lift_height_m: 0.04
  com_height_m: 0.62
  torso_roll_deg: 6        # over the stance foot: the stance hip roll planned at 64-66 % of its limit, not 76-79 %
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.8, final: 1.5}
