# expect: 4:1: stability: Input should be 'static' or 'dynamic', found 'dinamic' (did you mean 'dynamic'?)
# fault: misspelt stability
robot: tulip
stability: dinamic
walk:
  steps: 4
