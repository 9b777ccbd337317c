"""`gaitlab optimize`: find the free gait variables with an NLP in CasADi solved by IPOPT.

Decision variables: the free phase variables p (marked in the file's `optimize.free` with bounds)
and the leg joint angles q_k at collocation samples (τ = ¼, ½, ¾, 1 of every phase). Constraints
at every sample: the task-space equality task(q_k) = x_d,k(p) (the IK as a constraint), the static
margin b − A c_xy(q_k) ≥ m (the same CasADi expression the checker evaluates), joint position
limits, static torques |α G_R + (1 − α) G_L| ≤ τ_max, swing-foot clearance, a cart-table ZMP inside
the polygon by the robot's required ZMP margin (the checker's `zmp_margin`) plus a safety for the
angular momentum it neglects; when durations are free also joint speeds (J q̇_k = ẋ_d,k, |q̇_k| ≤ q̇_max).

The free posture variables enter the postures affinely (CoM height, lateral shift and offset, torso
pitch, lift and kick heights, backswing, reach), so x_d,k(p) = A_k p + b_k is exact; the map is
measured by perturbing the variables and verified to be affine. Every solution is then checked by
the full checker (gaitlab check) before anything is written, and written back into the phase file
with its comments and layout kept.
"""
