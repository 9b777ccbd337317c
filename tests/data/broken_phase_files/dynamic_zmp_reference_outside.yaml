# expect: 5:1: dynamic: phase ... at t = ... s: the ZMP reference is 10.0 mm outside the support polygon shrunk by the ZMP margin (zmp_margin_m 0.01 m, zmp_shift_m 0.1 m along the sole)
# fault: the ZMP reference rolls to the sole's edge, inside the 10 mm margin
robot: tulip
stability: dynamic
dynamic:
  zmp_shift_m: 0.1
walk:
  steps: 6
  step_length_m: 0.1
  durations_s: {initial: 1.0, single_support: 0.5, double_support: 0.1, final: 1.0}
