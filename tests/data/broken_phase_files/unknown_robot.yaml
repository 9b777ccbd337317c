# expect: 3:1: robot: no robot 'tulp' (did you mean 'tulip'?); known: ...tulip... (searched ...
# fault: misspelt robot
robot: tulp
walk:
  steps: 4
