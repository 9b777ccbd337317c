# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json
# Kick with the right foot: CoM over the left foot, swing back, fast swing through the ball, land.
# The strike is planned within the motors: `gaitlab check` judges the inverse dynamics of the motion
# (`joint_torque`, the table's feed-forward), and the stance knee carries the swing's reaction. At
# 0.35 s and 0.20 m that plan asked 115 % of the stance knee's limit; the torque of the strike grows
# with reach / duration², the ball's roll with the foot's speed, reach / duration. A 0.42 s strike
# over 0.24 m with the CoM at 0.63 m (a straighter stance knee) asks 97 %, and the foot's peak speed
# drops only from 1.60 to 1.52 m/s: played with its inverse dynamics fed forward (format 2), a ball
# at the toe rolls 1.60 m (1.23 m before). The shifts before and after the kick take 1.0 s (4.62 s
# in all): the soccer episodes kick several times per goal.
robot: tulip
ik_gains: {position_per_s: 150, orientation_per_s: 150}   # the fast kick phase needs tighter CLIK feedback
description: Kick with the right foot.
kick:
  foot: right
  backswing_m: 0.08
  reach_m: 0.24
  lift_height_m: 0.05
  kick_height_m: 0.04
  com_height_m: 0.63
  durations_s: {initial: 1.0, backswing: 1.0, kick: 0.42, retract: 0.6, place: 0.6, final: 1.0}
