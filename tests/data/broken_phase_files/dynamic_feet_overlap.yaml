# expect: 5:1: walk: phase 5 'step 2 land' (single_support, stance left) at t = ... s: the feet interpenetrate
# fault: dynamic side steps of 12 cm: the swinging sole passes through the stance sole
robot: tulip
stability: dynamic
walk:
  steps: 4
  step_length_m: 0.12
  direction_deg: 90
  durations_s: {initial: 1.0, single_support: 0.5, double_support: 0.1, final: 1.0}
