# expect: 6:3: dynamic.max_torque_fraction: Input should be greater than 0 (found 0)
# fault: no torque allowed at all
robot: tulip
stability: dynamic
dynamic:
  max_torque_fraction: 0
walk:
  steps: 4
