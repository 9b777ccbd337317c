# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# walk_backward_dynamic.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's walk_backward_dynamic.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Dynamic walk backward, 8 swings of 15 cm (1.05 m) at 0.5 s per step.
  [Scaled from tulip/walk_backward_dynamic.yaml by gaitlab gaits init: lengths x0.759,
  steps x0.753 forward, x0.556 sideways.]'
stability: dynamic
dynamic: {com_bounce_m: 0.0114, com_bounce_phase: -0.2}
walk:
  steps: 8
  step_length_m: 0.113
  direction_deg: 180
  lift_height_m: 0.0228
  com_height_m: 0.4474
  step_period_s: 0.5
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
