# expect: 4:1: max_torque_fraction: a dynamic gait's torque reserve is dynamic.max_torque_fraction
# fault: the static gaits' torque reserve in a dynamic gait
robot: tulip
max_torque_fraction: 0.7
stability: dynamic
walk:
  steps: 4
  step_length_m: 0.1
  step_period_s: 0.5
  double_support_fraction: 0.1
