# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# walk_forward_dynamic.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's walk_forward_dynamic.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Dynamic walk forward, 15 swings of 23 cm (3.22 m) at 0.48 s per step.
  [Scaled from tulip/walk_forward_dynamic.yaml by gaitlab gaits init: lengths x0.759,
  steps x0.753 forward, x0.556 sideways.]'
stability: dynamic
dynamic: {com_bounce_m: 0.019, com_bounce_phase: 0.25}
walk:
  steps: 43
  step_length_m: 0.057767
  lift_height_m: 0.0228
  com_height_m: 0.4474
  step_period_s: 0.48
  double_support_fraction: 0.06
  durations_s: {initial: 0.5, final: 0.5}
