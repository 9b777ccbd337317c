"""`gaitlab retime`: the fastest timing of a gait's joint path within the robot's limits (toppra).

The designer's cosine profile (eq. 2) is slow on purpose; this module keeps the *path* the CLIK
produced and changes only *when* the robot is where, with TOPP-RA (the `toppra` package, `seidel`
solver wrapper, the only one that works here). It writes a joint table in the usual format
(docs/joint-tables.md, plus a `retimed_from` metadata entry) only if the retimed 1 kHz samples pass
every check of `gaitlab check` and the retiming checks below.

Path, one segment per phase. Within phase i (stance sole frame S_j, duration t_f) the task vector is
linear in the progress σ = τ − sin(2πτ)/(2π) ∈ [0, 1] of eq. (2): x = x0 + σ (xf − x0). The path
parameter is s = σ·t_f ∈ [0, t_f] ("seconds of original progress"); the original timing is
s(t) = t_f σ(t/t_f), ṡ = 1 − cos(2πτ). The original time itself is a degenerate parameter: eq. (2)
makes dq/dt = 0 at both ends of every phase (q(t) − q(0) ∝ t³), where toppra's path velocity would
be unbounded and the grid wasted on a motionless path. q_leg(s) is a cubic spline through the 1 kHz
CLIK samples read at the original times t(s) (`phase_paths`); arms and head are held still, as in
every gait. Each phase starts and ends at rest (ṡ = 0): the stance foot changes only while the
robot stands still, where the ZMP is the CoM's ground projection and the static design (paper
§3) holds, and the task is re-expressed in the new stance frame with the joints continuous.

Constraints, in toppra's (u = s̈, x = ṡ²) form with q′ = dq/ds, q″ = d²q/ds² at each gridpoint:
- joint speed |q′| ṡ ≤ v_max (toppra `JointVelocityConstraint`), leg joints [rad/s];
- joint acceleration |q′ u + q″ x| ≤ `JOINT_ACCELERATION_LIMIT_RAD_S2` (`JointAccelerationConstraint`);
- joint torque, every joint (`torque_coefficients`): rigid-body inverse dynamics of the whole robot
  standing on a sole, that sole the fixed root of the tree (`StanceInverseDynamics`, the same as
  pinocchio's RNEA on the floating base with the sole held at rest), plus armature ⊙ q̈. In single
  support the stance sole carries everything; in double support both soles are at rest and the
  load is split by the gait's α as the runtime's gravity compensation assumes,
  τ = α τ_R + (1 − α) τ_L (`InverseDynamics.torque`). The coefficients are toppra's
  SecondOrderConstraint ones, c = τ(q, 0, 0), a = τ(q, 0, q′) − c, b = τ(q, q′, q″) − c, computed in
  compiled batches for all phases at once (`path_dynamics`; toppra would call a Python function
  three times per gridpoint, 12x slower with pinocchio, see the benchmark). Gearbox friction stays
  inside the limit: |τ + d q̇| + f_c ≤ τ_max (robot.yaml's viscous d and Coulomb f_c), the viscous
  term d|q′|√x bounded by a tangent line of √x (`DAMPING_TANGENT_FRACTION`);
- ZMP inside the support polygon by a margin m (`zmp_coefficients`): the ground's wrench on the robot
  at the stance origin O, f = Ṗ − M g and n_O = L̇_O − c × M g, is affine in (u, x) along a path (the
  momenta are linear in q̇ = q′ ṡ), so with p = (−n_y, n_x)/f_z every edge a_kᵀ p ≤ b_k − m becomes
  −(b_k − m) f_z + a_k,y n_x − a_k,x n_y ≤ 0, linear while f_z > 0, which is required as well
  (f_z ≥ `MIN_NORMAL_FORCE_FRACTION` M g). `zmp_model="full"` (default) takes the wrench from the full
  multibody dynamics of `gaitlab.model.zmp`. `zmp_model="point_mass"` is the cart-table / LIPM model
  p = c_xy − c_z c̈_xy / (g + c̈_z) (with c̈ = c′ s̈ + c″ ṡ², here from the exact linear momentum),
  i.e. n_O = c × f: it neglects the rate of angular momentum about the CoM, L̇_G, which on TULip's
  swinging legs moves the ZMP by up to ~25 mm, so that model needs the tightening loop below;
- the ZMP near the CoM's ground projection, |p − c_xy| ≤ E per axis (`excursion_coefficients`, the
  same wrench about that point, default `ZMP_EXCURSION_M`). Not a limit of the rigid-body model but
  of the runtime: a time-optimal timing is bang-bang, its ZMP jumps across the support polygon, and
  PD playback with gravity feed-forward only cannot follow that in MuJoCo (the robot rolls over the
  stance foot's edge; see the constant for the measurements).

Output. toppra bounds the constraints at the gridpoints only: each grid interval at both ends
(interpolation discretization) with s̈ constant over it. `PathTiming` evaluates exactly that
solution (toppra's `ParametrizeConstAccel`, vectorised): q = q(s(t)) stays on the path, and
q̈ = q′ s̈ + q″ ṡ² is what was constrained, so the 1 kHz samples break a limit by at most ~0.2 %
(measured; s̈ jumps at gridpoints, the bang-bang profile of a time-optimal timing). toppra's default
`compute_trajectory` output, a cubic spline through the gridpoints (`output="spline"`), smooths those
jumps and overshoots by 20 % in acceleration and tens of mm in ZMP; it is kept for comparison only.
Each phase's duration is rounded up to whole sample periods, a uniform slow-down (each constraint's
feasible set in (u, x) is convex and contains rest, so it keeps holding).

Verification and tightening. The retimed gait is analysed like any other (CoM, α, τ_g, ZMP from the
full dynamics, margins) at 1 kHz, and every sample is checked: speed, acceleration and torque (the
inverse dynamics at the sampled q, q̇, q̈ with friction) against their limits, the full-dynamics ZMP
against the required margin and excursion, rest at the phase boundaries (`retime_checks`), plus all
of `run_checks`. A phase whose samples break a limit is retimed with its limits scaled down by the
overshoot (`LIMIT_BACKOFF`), or its ZMP margin raised / excursion lowered by the shortfall
(`ZMP_MARGIN_STEP_M`), at most `MAX_ATTEMPTS` rounds. The raised margin never exceeds what the
phase has at rest (`zmp_margin_at_rest_m`: the CoM's static margin along its path), where every
timing would be refused. Phases are independent, so only the failing ones are retimed again.

A gait that passes `gaitlab check` always retimes, at worst to its own timing: a phase that cannot
be retimed faster within the limits (no feasible timing, the fastest one not faster than designed,
or samples that still break a limit when no setting can be tighter or the attempts run out) keeps
its designed timing, its samples the designed ones, and the report says which and why. Its ZMP
margin is then the one `gaitlab check` accepted (≥ 0), not the retiming's. It does so only where its
designed timing keeps the retiming's other limits (speed, 20 rad/s², torque with friction, |ZMP − CoM|);
otherwise it takes the slower timing within the limits: a phase can come out slower than designed
where the original timing breaks one (the transfers of the walks reach 21-38 mm of excursion;
`kick` is faster than 20 rad/s² allows). Refused (no table): a ZMP margin more than a phase has even
at rest (`--zmp-margin` above the gait's static margin), or a phase with neither a timing within the
limits nor a designed timing that keeps them.
"""
