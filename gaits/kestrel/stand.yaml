# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# stand.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's stand.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
description: 'Hold the standing posture. [Scaled from tulip/stand.yaml by gaitlab
  gaits init: lengths x0.759, steps x0.753 forward, x0.556 sideways.]'
phases:
- {name: hold, kind: double_support, stance: right, duration_s: 3.0}
