# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# kick_left.yaml for kestrel: written by `gaitlab gaits init`, scaled from tulip's kick_left.yaml
# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.
robot: kestrel
ik_gains: {position_per_s: 150, orientation_per_s: 150}
description: 'Kick with the left foot (kick_right mirrored). [Scaled from tulip/kick_left.yaml
  by gaitlab gaits init: lengths x0.759, steps x0.753 forward, x0.556 sideways.]'
mirror: true
kick:
  foot: right
  backswing_m: 0.0607
  reach_m: 0.1214
  lift_height_m: 0.0379
  kick_height_m: 0.0303
  com_height_m: 0.4474
  durations_s: {initial: 1.0, backswing: 1.0, kick: 0.35, retract: 0.6, place: 
      0.6, final: 1.0}
