# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# turn_left_dynamic.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's turn_left_dynamic.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Dynamic point turn to the left, 4 swings of 30 deg (90 deg in all).
  [Scaled from tulip/turn_left_dynamic.yaml by gaitlab gaits init: lengths x0.759,
  steps x0.753 forward, x0.556 sideways.]'
stability: dynamic
walk:
  steps: 10
  turn_deg: 10.0
  lift_height_m: 0.0228
  com_height_m: 0.4474
  step_period_s: 0.5
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
