# expect: 4:1: dynamic: planning settings need `stability: dynamic`
# fault: a dynamic: block in a static gait
robot: tulip
dynamic:
  zmp_shift_m: 0.02
walk:
  steps: 4
