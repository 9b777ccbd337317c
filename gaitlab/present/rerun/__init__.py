"""Rerun recordings of gaits (`gaitlab view`) and of MuJoCo runs (`gaitlab play --record`).

Each kind of recording has its own application id (`sinks.GAIT_APP_ID`, `PLAYBACK_APP_ID`,
`EPISODE_APP_ID`) and sends its layout as the active one, so that recordings of different kinds
opened in one viewer keep their own layouts; its name and properties (`gaitlab` in the viewer's
recording panel) say what it shows. What changes over time is shown at 100 Hz (`decimate`), what
does not is logged once as static data. docs/recordings.md shows what each layout looks like.

Rerun is imported only inside functions, in every module of this package (importing rerun
takes ~0.4 s; importing these modules does not pay it). Whole trajectories are sent as columns (`send_columns`):
logging everything below one `log` call per entity and sample costs ~8 ms a sample, columns ~40 µs
(tests/bench/test_bench_view.py). Recordings are written to an `.rrd` file with
a file sink (no viewer); a viewer is spawned only when asked for and a display exists.

Gait recordings (timeline `gait_time`, seconds from the start of the gait), world frame as the
gait's (x forward, z up, origin on the ground midway between the soles at the start):

    world                                    view coordinates (right-handed, z up)
    robot/<urdf name>/visual_geometries/…    the URDF's link geometry (rerun's URDF loader; no collision geometry)
    robot/tf_static                          the URDF's joint origins (static)
    robot/joint_transforms/<joint>           every actuated joint's transform over time
    robot/base_pose                          the root link (torso) in the world over time
    robot/base_pose_at_start                 its first pose (static: the robot is whole while the rest loads)
    world/com, world/com_projection          CoM and its ground projection [m]
    world/zmp                                ZMP on the ground [m]
    world/support_polygon                    the polygon of the current phase (changes per phase)
    world/margin                             segment from the CoM projection to the nearest polygon
                                             edge (green: margin ≥ required, red: below)
    world/swing_path/{left,right}            swing-foot sole paths (static)
    world/footprints/{left,right}            every placement of each foot (static)
    phase/log, phase/current                 phase name when it changes (text log, text document)
    plots/margin_m, /required                static and ZMP margins; the required margin [m]
    plots/alpha                              gravity-compensation blend α
    plots/joint_angle_deg/<joint>, /limits   q; its lower and upper limits [deg]
    plots/joint_velocity_deg_s/<joint>, /limits   q̇; ± its velocity limit [deg/s]
    plots/gravity_torque_Nm/<joint>, /peak, /continuous   τ_g; ± the peak and continuous motor limits [N·m]

(a limit is a line of two samples, at the start and the end).

Playback recordings (timeline `sim_time`, the robot's clock [s]) hold the same `robot/…` entities
(measured joint angles; base from the simulator's ground truth, else orientation from the IMU) and

    world/com, world/com_projection          the measured CoM and its ground projection [m]
    world/footprints/{left,right}            where each foot stood (its touch sensors carrying weight)
    world/planned_footprints/{left,right}    where the tables meant each foot to stand (static, paler)
    plots/joint_angle_deg/<joint>            desired (wide, light) and measured (thin) angle [deg]
    plots/torque_Nm/<joint>, /limits         PD part, gravity part, torque sent; ± peak limit [N·m]
    plots/foot_force_N/{left,right}          the four corner touch sensors of each foot [N]
    plots/torso_attitude_deg                 roll, pitch, yaw from the IMU quaternion [deg]
    plots/damping                            1 while the supervisor holds the safe (damping) state
    events                                   start, table changes, safety events and falls
"""
