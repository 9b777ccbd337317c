"""Small phase files the tests write to a temporary folder."""

TWO_STEPS = """robot: tulip
description: two short steps, for the command line tests
walk:
  steps: 2
  step_length_m: 0.06
  lift_height_m: 0.03
  com_height_m: 0.62
  durations_s: {initial: 1.0, single_support: 1.6, double_support: 1.2, final: 1.0}
"""

EDGE_MARGIN = """robot: tulip
description: four steps whose worst static margin is exactly the required 10 mm (issue 19)
walk:
  steps: 4
  step_length_m: 0.10
  lift_height_m: 0.04
  com_height_m: 0.62
  lateral_com_shift_m: 0.05
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
"""
