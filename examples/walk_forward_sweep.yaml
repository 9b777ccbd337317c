# A sweep of the shipped walk forward (docs/sweeps.md): 8 step lengths x 5 lift heights x 5 CoM
# heights = 200 variants. Run it with
#   gaitlab sweep examples/walk_forward_sweep.yaml --out sweeps/walk_forward --jobs 2 --progress
base: ../gaits/tulip/walk_forward.yaml
tables: none
variables:
  walk.step_length_m: {range: {start: 0.04, stop: 0.18, step: 0.02}}
  walk.lift_height_m: {range: {start: 0.02, stop: 0.06, step: 0.01}}
  walk.com_height_m: {range: {start: 0.58, stop: 0.66, step: 0.02}}
