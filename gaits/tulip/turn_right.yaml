# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
robot: tulip
max_torque_fraction: 0.7   # the motors at x0.7 still deliver the plan (docs/balance.md)
description: Point turn to the right on the spot, 7 swings of -15 deg (90 deg in all).
walk:
  steps: 7
  turn_deg: -15
  lift_height_m: 0.04
  com_height_m: 0.62
  torso_roll_deg: 5        # over the stance foot: the stance hip roll planned at 66 % of its limit, not 76 %
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
