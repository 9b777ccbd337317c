# yaml-language-server: $schema=../docs/schemas/phase-file.schema.json
# walk_forward with fewer, longer steps: 7 swings of 18.3 cm for the same 1.1 m, six CoM transfers
# instead of eleven, so `gaitlab retime` makes it 1.56x faster than the shipped 12 swings of 10 cm.
# Not shipped: with today's stabilizer it loses the 60 N swing-side push the shipped walk holds
# (docs/balance.md, "What limits the retimed walk"). The CoM is lower (0.60 m: at 0.61 m the knee
# straightens to 11.5 deg and the floor rolls are lost) and the torso leans 10 deg forward (the
# knee torque of the long stance falls from 82 % to the hip roll's 75 %; the 10 mm box holds).
robot: tulip
description: Statically stable walk forward, 7 swings of 18.3 cm (1.1 m), for retiming.
walk:
  steps: 7
  step_length_m: 0.18333
  lift_height_m: 0.04
  com_height_m: 0.60
  torso_pitch_deg: 10
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
