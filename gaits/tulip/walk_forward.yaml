# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# Walk forward: 12 swings of 10 cm, 1.1 m in all. Lower CoM than standing for knee bend in the swings.
robot: tulip
description: Statically stable walk forward, 12 swings of 10 cm (1.1 m).
walk:
  steps: 12
  step_length_m: 0.10
  lift_height_m: 0.04
  com_height_m: 0.62
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
