# Terrain perception (services/perception, docs/perception.md). Heights in m, times in s.
# The paper has no symbols for perception except the plane of eq. (terrain_plane), A_P p = b_P;
# the noise symbols follow elevation mapping (Fankhauser et al. 2014): sigma_m, sigma_p.

# the robot-centric elevation map, world frame (W), one Kalman filter per cell
map:
  resolution: 0.02     # m, cell side
  size: 128            # cells per side: 2.56 m
  grid_factor: 4       # cells per side of one TerrainEstimate grid cell: 32 x 32 cells of 0.08 m
  center_ahead: 0.30   # m: window centre ahead of the torso, along the heading
  sigma_m: 0.005       # σ_m: height noise of one scan sample (the scanner's noise_std)
  sigma_p: 0.002       # σ_p, m/√s: variance growth of a cell per second without samples
  gate: 4.0            # Mahalanobis gate of a sample against its cell
  reset_after: 3       # gated samples in a row that replace the cell

# the plane A_P, b_P of each foothold region: tangent at the foothold of a robust local fit
fit:
  model: quadratic     # plane | quadratic | cubic
  radius: 0.10         # m, region radius (a foot is 0.135 m long)
  kernel_sigma: 0.05   # m, Gaussian distance weight of the samples (0: uniform)
  tukey_c: 4.5         # inlier bound, in σ of each sample
  sigma_model: 0.001   # m, added to every sample's σ
  misfit_at_radius: 0.004  # m, more at the region's edge: the model's truncation error
  iterations: 10       # robust reweighting passes (at most)
  min_support_curved: 12   # fewer inliers: the plane model
  min_support_plane: 4     # fewer inliers: no plane for the region
  slope_prior: 2.0         # prior std of the gradient (ridge)
  curvature_prior: 20.0    # prior std of the 2nd-order coefficients, 1/m
  cubic_prior: 200.0       # prior std of the 3rd-order coefficients, 1/m²

# the landing region when no fresh LocomotionPlan names the next footstep: the other foot's sole
# + R_z(yaw) [step_length, ±step_width]
landing:
  step_length: 0.15    # m (0.4 m/s × T_st = 0.38 s)
  step_width: 0.20     # m (mpc.yaml step_width)
  plan_timeout: 0.25   # s of sim time between RobotState and LocomotionPlan

health:
  scan_stale: 0.25     # s without a HeightScan (wall clock; or sim time behind RobotState)
  state_stale: 0.25    # s without a RobotState (wall clock; not in lockstep)
  period: 1.0          # s between ServiceHealth messages (and on every mode change)
