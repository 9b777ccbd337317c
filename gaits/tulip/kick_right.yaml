# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# Kick with the right foot: CoM over the left foot, swing back, fast swing through the ball, land.
# reach_m 0.20: played with its inverse dynamics fed forward (format 2), the foot follows the plan
# and a ball at the toe rolls 1.23 m (at 0.16 m it rolled 0.95 m; with τ_g alone the lagging,
# saturated PD overshot and it rolled 1.36 m); 0.20 m is as far as the ZMP margin allows. At the
# strike the plan asks 114 % of the stance knee's torque limit for an instant (107 % at 0.16 m): the
# guard saturates it, and `gaitlab check` judges a static gait by its static torque. The shifts
# before and after the kick take 1.0 s (4.55 s in all, from 6.35 s): the soccer episodes kick five
# to eight times per goal.
robot: tulip
ik_gains: {position_per_s: 150, orientation_per_s: 150}   # the fast kick phase needs tighter CLIK feedback
description: Kick with the right foot.
kick:
  foot: right
  backswing_m: 0.08
  reach_m: 0.20
  lift_height_m: 0.05
  kick_height_m: 0.04
  com_height_m: 0.62
  durations_s: {initial: 1.0, backswing: 1.0, kick: 0.35, retract: 0.6, place: 0.6, final: 1.0}
