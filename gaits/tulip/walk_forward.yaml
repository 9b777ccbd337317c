# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# Walk forward: 12 swings of 10 cm, 1.1 m in all. Lower CoM than standing for knee bend in the swings.
robot: tulip
max_torque_fraction: 0.7   # the motors at x0.7 still deliver the plan (docs/balance.md)
description: Statically stable walk forward, 12 swings of 10 cm (1.1 m).
walk:
  steps: 12
  step_length_m: 0.10
  lift_height_m: 0.04
  com_height_m: 0.62
  torso_roll_deg: 5        # over the stance foot: the stance hip roll planned at 65 % of its limit, not 75.5 %
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
