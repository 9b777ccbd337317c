# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# walk_forward.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's walk_forward.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Statically stable walk forward, 7 swings of 18.3 cm (1.1 m). [Scaled
  from tulip/walk_forward.yaml by gaitlab gaits init: lengths x0.759, steps x0.753
  forward, x0.556 sideways.]'
walk:
  steps: 13
  step_length_m: 0.06905
  lift_height_m: 0.0303
  apex_fraction: 0.7
  com_height_m: 0.4474
  torso_pitch_deg: 10
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 
      1.5}
