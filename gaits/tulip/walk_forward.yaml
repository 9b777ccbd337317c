# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# Walk forward: 7 swings of 18.3 cm, 1.1 m in all. Fewer, longer steps than the 12 of 10 cm it
# replaced: six CoM transfers instead of eleven, which is what the retimed walk's time goes to
# (docs/balance.md, "What limits the retimed walk"). The CoM is as high as the legs reach with that
# step (0.61 m; 0.62 m needs 0.591 m of a 0.580 m leg), lower than standing for knee bend in the swings.
robot: tulip
description: Statically stable walk forward, 7 swings of 18.3 cm (1.1 m).
walk:
  steps: 7
  step_length_m: 0.18333
  lift_height_m: 0.04
  com_height_m: 0.61
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
