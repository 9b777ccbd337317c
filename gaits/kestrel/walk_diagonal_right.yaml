# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# walk_diagonal_right.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's walk_diagonal_right.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Walk diagonally forward to the right, 6 swings of 6 cm at -45 deg (0.30
  m). [Scaled from tulip/walk_diagonal_right.yaml by gaitlab gaits init: lengths x0.759,
  steps x0.753 forward, x0.556 sideways.]'
walk:
  steps: 11
  step_length_m: 0.01665
  direction_deg: -45
  lift_height_m: 0.0303
  com_height_m: 0.4474
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.8, final: 
      1.5}
