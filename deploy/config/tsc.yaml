# Task-space controller (services/wbc): the paper's Table II, Section III-H.
# Names follow the paper's symbols. Torso rows are [CoM x, y, z; torso roll, pitch, yaw];
# swing rows are [foot x, y, z; foot pitch, foot yaw] (a line foot's roll is not a task).

# PD task gains, eq. (PD_task_command)
K_P_t: [100, 100, 100, 10, 10, 20]
K_D_t: [30, 30, 50, 50, 50, 50]
K_P_sw: [350, 350, 560, 70, 70]
K_D_sw: [10, 10, 17, 7, 7]
K_P_q: 20       # joint posture (Table II: 1/0.2; raised, docs/wbc.md "Where stride departs")
K_D_q: 9
K_D_CM: 3       # centroidal angular momentum damping, k̇_G = −K_D k_G

# objective weights of eq. (TSC)
Q_t: 1
Q_sw: 5          # Table II: 0.7; raised, docs/wbc.md "Where stride departs"
Q_q: 0.02
Q_qdd: 0.005
Q_CM: 0.3
R_tau: 1.0e-8
R_u: 1.0         # Table II: 0.01; raised, docs/wbc.md "Where stride departs"
qdd_max: 200    # rad/s²

# Feedforward of the CoM, torso and angular-momentum tasks while a plan is tracked (docs/wbc.md
# "Plan feedforward"): planned_states differences the plan's knots (the paper's reading);
# contact_wrench takes what the planned contact wrench u^d does in this QP's own model. They agree
# unless the planner was told of an external wrench, which the QP's dynamics do not hold.
plan_feedforward: contact_wrench

# line-foot contact wrench cone, eq. (CWC1) (not in Table II); l_h and l_t come from the model's
# heel and toe frames
contact:
  mu: 0.6
  F_z_max: 500
  roll_free: true   # the foot may roll about its heel-toe line (no roll row in J_c q̈ + J̇_c q̇ = 0)

swing:                 # the swing foot's reference (docs/wbc.md "Swing")
  height: 0.08           # apex clearance above the higher of lift-off and landing (m)
  pitch_blend: 0.7       # last fraction of the swing over which the foot pitches to the foothold
                         # (0.3 left a flat foot at touchdown on a 22° slope: toe strike; docs/perception.md)
  min_replan_time: 0.03  # s before touchdown after which a moved foothold is ignored
  touchdown_speed: 0.1   # m/s of descent with which the foot reaches the foothold

weight_shift:            # start-up: double support before the first lift-off (gait.yaml: duration)
  fraction: 0.6          # of the way from the support centre to the first stance foot

# posture reference: the model's <stride_nominal_posture> unless q_nominal (18 values, URDF joint
# order) is given here. Arm-swing heuristic (Section III-H):
# shoulder pitch = nominal + arm_swing_gain · (opposite hip pitch − its nominal)
arm_swing_gain: 1.0
standing_com_height: 0   # ≤ 0: hold the CoM height found when the standing reference starts

# Not in the paper: an estimate of the external wrench about the CoM from the centroidal momentum
# (measured rate minus the QP's predicted rate, low-passed). The QP does not use it; it goes to the
# planners in GaitState (docs/wbc.md "External wrench observer").
external_wrench_observer:
  enabled: true
  time_constant: 0.1         # s
  gate_after_touchdown: 0.04 # s without updates after a touchdown (impact transients)
  max_force: 300             # N
  max_torque: 100            # N m

# Not in the paper: the controller's own stepper when plans are lost while walking (the planner
# died, the link is cut; safety.plan_stale_s): footholds at the capture point predicted for the
# touchdown (lateral: plus the offset of in-place stepping at step_width), the CoM on the linear
# inverted pendulum over the stance foot; after `steps` steps it stands (docs/reliability.md)
fallback_stepper:
  steps: 1
  step_width: 0.16       # m between the feet's centre lines (the walk's)
  max_step_length: 0.3   # m along the stance foot's heading
  max_step_width: 0.35   # m

safety:
  state_stale_s: 0.05    # RobotState older than this → joint damping
  damping_kd: 2.0        # Nm s/rad
  plan_stale_s: 0.15     # no plan newer than this (sim time since its observation) → plans lost:
                         # finish the step on the last plan's horizon, then stand (docs/reliability.md)
  qp_dump_dir: /tmp      # failed QPs are written here as stride-qp problem files
  max_qp_dumps: 5

qp:
  # active_set: Goldfarb–Idnani on the equality-reduced QP (hands a problem it cannot answer to the
  # interior point); interior_point: the Mehrotra interior point on every tick (docs/qp.md)
  solver: active_set
  max_iterations: 60
  tolerance: 1.0e-6
