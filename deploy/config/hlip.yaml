# H-LIP stepping baseline (services/planners/hlip): Xiong & Ames 2022, keys are their symbols.
# The paper's gait: single support of T_st = 0.38 s, no double support.
T_SSP: 0.38          # single-support (stance) duration, s
T_DSP: 0.0           # double-support duration, s (only 0 is supported)
z0: 0.0              # CoM height above the sole, m; 0 = the model's nominal height (0.648 m)
step_width: 0.2      # w of the lateral period-2 orbit: the feet alternate +-w about the path, m
K: deadbeat          # K = [1, coth(lambda T)/lambda]; or a list [K_p, K_v]
dc_max: [0.5, 0.4]   # step bounds (sagittal, lateral) in the heading frame, m (the MPC's)
w_min: 0.08          # the landing foot stays at least this far on its own side, m (the MPC's)
rate_hz: 50.0        # LocomotionPlan publishing rate of stride-hlip
