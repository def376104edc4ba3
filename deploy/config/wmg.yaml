# Walking motion generator baseline (services/planners/wmg): Herdt et al. 2010. Cart-table model
# with CoM jerk input and the footholds as QP variables; the weights are the reference code's
# (velocity 1, CoP centering 1e-6, jerk 1e-5), the sampling is adapted to the paper's single
# support of T_st = 0.38 s (docs/experiments.md).
T_st: 0.38             # single-support duration, s
T_tr: 0.02             # transition sample at the start of each stance, s (the CoP changes foot)
samples_per_step: 4    # then 4 samples of T = (T_st - T_tr)/4 = 0.09 s
N: 20                  # samples in the horizon: four stances, 1.52 s (reference: 16 x 0.1 s)
h: 0.0                 # CoM height, m; 0 = the model's nominal height (0.648 m)
alpha: 1.0             # velocity tracking weight
beta: 1.0e-6           # CoP centering weight
gamma: 1.0e-5          # jerk weight
cop_half_width: 0.005  # CoP bound across the line foot, m (heel/toe bounds come from the model)
dc_max: [0.5, 0.4]     # step bounds along / across the previous foot, m (the MPC's)
w_min: 0.08            # the landing foot stays at least this far on its own side, m (the MPC's)
step_width: 0.2        # nominal width for footholds no sample constrains, m
min_first_sample: 0.005  # s; a shorter first sample is merged with the next
qp_max_iterations: 100
qp_tolerance: 1.0e-9
rate_hz: 50.0          # LocomotionPlan publishing rate of stride-wmg
