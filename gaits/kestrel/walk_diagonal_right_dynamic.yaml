# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# walk_diagonal_right_dynamic.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's walk_diagonal_right_dynamic.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Dynamic diagonal walk to the right, 6 swings of 10 cm (0.35 m forward,
  0.35 m sideways). [Scaled from tulip/walk_diagonal_right_dynamic.yaml by gaitlab
  gaits init: lengths x0.759, steps x0.753 forward, x0.556 sideways.]'
stability: dynamic
walk:
  steps: 16
  step_length_m: 0.018533
  direction_deg: -45
  lift_height_m: 0.0228
  com_height_m: 0.4474
  step_period_s: 0.5
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
