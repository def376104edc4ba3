# Orientation-aware MPC (services/mpc). Defaults are the paper's Table I; keys are its symbols.
# Vectors are [x, y, z] (or [roll, pitch, yaw] for Theta); gamma_* are the per-group decay rates.
T_s: 0.04          # prediction time step, s
N: 14              # horizon
N_le: 3            # stages with the leg-extension constraint
T_st: 0.38         # stance duration (fixed-timing single-support gait), s

Q_p: [8.0e2, 2.0e3, 3.0e4]
gamma_p: 1.0
Q_v: [5.0e2, 5.0e3, 5.0e2]
gamma_v: 0.9
Q_Theta: [750.0, 75.0, 1250.0]
gamma_Theta: 0.8
Q_Theta_dot: [8.0e2, 2.0e3, 3.0e4]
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

mu: 0.5              # friction coefficient of the line foot
F_z_max: 1000.0      # N

h_c: 0.0             # CoM height above the terrain, m (0: the model's nominal height)
step_width: 0.2      # nominal lateral foot spacing used by the foothold reference, m
foothold_reference: capture_point   # or hlip

discretization: forward_euler   # the paper's; or zero_order_hold
# Not in the paper (0 = off): integrates the gap between measured and predicted ṗ_c, Θ̇ as an
# unmodeled acceleration added to d. It absorbs persistent pushes and forward Euler's lever-arm lag.
disturbance_gain: 0.3

qp_max_iterations: 50
qp_tolerance: 1.0e-6
warm_start: false    # true: start the IPM from the previous solution (better median, worse tail; docs/mpc.md)
failure_dump_dir: ""   # "" = <temp>/stride-mpc
max_failure_dumps: 5

rate_hz: 50.0          # LocomotionPlan publishing rate of stride-mpc
input_timeout_s: 0.1   # RobotState older than this makes the service degraded
