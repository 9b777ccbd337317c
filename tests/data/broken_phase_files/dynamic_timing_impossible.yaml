# expect: 5:1: walk: phase 0 'initial' (initial, stance right) at t = ... s: no CoM path from standing through these footsteps back to standing keeps the ZMP inside the support polygons (following the ZMP reference it leaves them by ... mm here); lengthen the initial
# fault: 50 ms to set off: the CoM cannot get over the first stance foot before the other foot lifts
robot: tulip
stability: dynamic
walk:
  steps: 4
  step_length_m: 0.1
  durations_s: {initial: 0.05, single_support: 0.6, double_support: 0.1, final: 1.0}
