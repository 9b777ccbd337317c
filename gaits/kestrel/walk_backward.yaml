# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# walk_backward.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's walk_backward.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Statically stable walk backward, 6 swings of 6 cm (0.30 m). [Scaled
  from tulip/walk_backward.yaml by gaitlab gaits init: lengths x0.759, steps x0.753
  forward, x0.556 sideways.]'
walk:
  steps: 6
  step_length_m: 0.0452
  direction_deg: 180
  lift_height_m: 0.0303
  com_height_m: 0.4474
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 
      1.5}
