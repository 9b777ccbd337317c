# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# Walk forward: 7 swings of 18.3 cm, 1.1 m in all. Few long steps: the retimed walk's time goes to
# its CoM transfers, one per swing (docs/balance.md, "What limits the retimed walk"). The CoM is lower
# than standing (0.60 m: at 0.61 m the trailing knee straightens and the floor rolls are lost), the
# torso leans 10° forward (the long stance's knee torque falls under the hip roll's), and the swing
# foot is 70 % of the way at its apex (a foot that a push brings down early lands near its target).
robot: tulip
description: Statically stable walk forward, 7 swings of 18.3 cm (1.1 m).
walk:
  steps: 7
  step_length_m: 0.18333
  lift_height_m: 0.04
  apex_fraction: 0.7
  com_height_m: 0.60
  torso_pitch_deg: 10
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
