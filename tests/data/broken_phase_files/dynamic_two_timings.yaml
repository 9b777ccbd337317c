# expect: 5:1: walk: durations_s.single_support and step_period_s both set the step timing; give one of them
# fault: the step timing given twice
robot: tulip
stability: dynamic
walk:
  steps: 4
  step_period_s: 0.5
  double_support_fraction: 0.1
  durations_s: {single_support: 0.4}
