# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# side_step_left.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's side_step_left.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Side steps to the left, 6 swings of 4 cm (0.20 m); the left foot leads.
  [Scaled from tulip/side_step_left.yaml by gaitlab gaits init: lengths x0.759, steps
  x0.753 forward, x0.556 sideways.]'
walk:
  steps: 11
  step_length_m: 0.0111
  direction_deg: 90
  lift_height_m: 0.0303
  com_height_m: 0.4474
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.8, final: 
      1.5}
