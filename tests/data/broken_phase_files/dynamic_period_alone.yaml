# expect: 5:1: walk: give step_period_s and double_support_fraction together
# fault: a step period without its double-support fraction
robot: tulip
stability: dynamic
walk:
  steps: 4
  step_period_s: 0.5
