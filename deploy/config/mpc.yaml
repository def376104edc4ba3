# Orientation-aware MPC (services/mpc). Defaults are the paper's Table I; keys are its symbols.
# Vectors are [x, y, z] (or [roll, pitch, yaw] for Theta); gamma_* are the per-group decay rates.
T_s: 0.04          # prediction time step, s
N: 14              # horizon
N_le: 3            # stages with the leg-extension constraint
# T_st (0.38 s) is in gait.yaml: the gait state machine and every planner share it.

Q_p: [8.0e2, 2.0e3, 3.0e4]
gamma_p: 1.0
Q_v: [5.0e2, 5.0e3, 5.0e2]
gamma_v: 0.9
# Table I's pitch weights (Q_Theta_y 75, Q_Theta_dot_y 2e3; Q_Theta_dot equals Q_p, possibly a copy
# error, paper-notes.md) let the plan bring a pitched torso back with a time constant of about
# sqrt(2000/75) = 5 s, far beyond the 0.56 s horizon: under the paper's push the torso reached
# 1.23 rad. Pitch as roll (750) and pitch rate 200 (time constant 0.5 s): 0.41 rad, and the walking
# torso stays within 0.04 rad (docs/mpc.md, "Where stride departs", 6).
Q_Theta: [750.0, 750.0, 1250.0]
gamma_Theta: 0.8
Q_Theta_dot: [8.0e2, 200.0, 3.0e4]
gamma_Theta_dot: 0.8
R_F: [0.01, 0.01, 0.1]
gamma_F: 0.7
R_m: [0.1, 0.1, 0.1]
gamma_m: 0.5
R_c: [1.0e5, 1.0e6, 0.0]   # foothold weights (no decay), landing foot's yaw frame

dc_max: [0.5, 0.4]   # step size bound, stance foot's yaw frame, m
dc_max_z: 0.3
r_max: [0.4, 0.3]    # leg extension bound at a touchdown stage, m
M_b: 10.0            # big-M of the leg-extension constraint, m
w_min: 0.08          # leg-crossing guard: lateral clearance of the landing foot, m

mu: 0.5              # friction coefficient of the line foot (tsc.yaml 0.6, the plant 1.0)
F_z_max: 500.0       # N, the same as tsc.yaml: the planner never plans a force the controller refuses

h_c: 0.0             # CoM height above the terrain, m (0: the model's nominal height)
step_width: 0.2      # nominal lateral foot spacing used by the foothold reference, m
foothold_reference: capture_point   # or hlip
terrain_source: stance_plane   # the plane of eq. (10): the stance foot's plane at its touchdown (the
                               # paper's), or "estimate": perception's, with that as the fallback

discretization: forward_euler   # the paper's; or zero_order_hold
# Not in the paper (0 = off): integrates the gap between measured and predicted ṗ_c, Θ̇ as an
# unmodeled acceleration added to d. It absorbs persistent pushes and forward Euler's lever-arm lag.
disturbance_gain: 0.0   # off on the full robot (docs/mpc.md): the estimate below replaces it
# Not in the paper: the whole-body controller's estimate of an external wrench about the CoM (its
# centroidal-momentum observer, sent in GaitState) enters d as a known force and torque.
use_external_wrench_estimate: true

qp_solver: riccati   # Newton systems by a Riccati recursion over the stages; sparse_ldl: the earlier sparse LDLᵀ (docs/qp.md)
qp_max_iterations: 50
qp_tolerance: 1.0e-6
warm_start: false    # true: from the previous answer moved onto the new stages, cold on the tick after a touchdown (docs/mpc.md: off, it changes the wave walk)
failure_dump_dir: ""   # "" = <temp>/stride-mpc
max_failure_dumps: 5

rate_hz: 50.0          # LocomotionPlan rate of stride-mpc: sim time in lockstep, wall time in realtime
input_timeout_s: 0.1   # realtime: a RobotState older than this (wall time) makes the service degraded
terrain_timeout_s: 0.5 # a TerrainEstimate older than this (sim time) is not used: the MPC falls back
                       # to the plane of the stance foot at its touchdown
delay_compensation_s: 0.0  # one-way delay of the plan link to the controller, s: each solve starts
                           # from the state predicted this far ahead (SRB model, the last plans'
                           # wrench, touchdowns included); 0 = off (docs/mpc.md "Delay compensation")
