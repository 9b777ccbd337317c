# expect: 5:1: required_static_margin_m: a dynamic gait keeps a ZMP margin, not a static one: give dynamic.zmp_margin_m
# fault: a static margin for a dynamic gait
robot: tulip
stability: dynamic
required_static_margin_m: 0.02
walk:
  steps: 4
