# expect: 5:1: walk: phase 3 'transfer 1' (double_support, stance left) at t = ... s: the right leg would have to be ... m long from hip to ankle; it reaches 0.580 m
# fault: a dynamic walk of 32 cm steps: the legs cannot reach from one footstep to the next
robot: tulip
stability: dynamic
walk:
  steps: 4
  step_length_m: 0.32
  com_height_m: 0.62
  durations_s: {initial: 1.0, single_support: 0.6, double_support: 0.1, final: 1.0}
