# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# side_step_right_dynamic.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's side_step_right_dynamic.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Dynamic side steps to the right, 4 swings of 6.7 cm (0.20 m). [Scaled
  from tulip/side_step_right_dynamic.yaml by gaitlab gaits init: lengths x0.759, steps
  x0.753 forward, x0.556 sideways.]'
stability: dynamic
walk:
  steps: 10
  step_length_m: 0.012367
  direction_deg: -90
  lift_height_m: 0.0228
  com_height_m: 0.4474
  step_period_s: 0.45
  double_support_fraction: 0.1
  durations_s: {initial: 0.5, final: 0.5}
