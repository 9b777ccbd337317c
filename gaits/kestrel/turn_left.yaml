# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# turn_left.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's turn_left.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Point turn to the left on the spot, 7 swings of 15 deg (90 deg in all).
  [Scaled from tulip/turn_left.yaml by gaitlab gaits init: lengths x0.759, steps x0.753
  forward, x0.556 sideways.]'
walk:
  steps: 13
  turn_deg: 7.5
  lift_height_m: 0.0303
  com_height_m: 0.4474
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 
      1.5}
