# stride-wbc end-to-end: 20 N pushes at the torso for 0.2 s, in x then in y (issue 6).
name: push_xy
duration: 6.0            # s of sim time
mode: lockstep           # lockstep | realtime
rates:
  physics_hz: 1000       # fixed ODE step
  state_decimation: 1    # RobotState every tick (1 kHz)
  contact_decimation: 1  # ContactWrenches every tick
  clock_decimation: 1
  health_hz: 2
  velocity_command_hz: 10
physics:
  step_method: quick_step   # quick_step (PGS, default) | world_step (exact LCP, 2.3x slower), docs/plant.md
  quickstep_iterations: 40
  mu: 1.0
  contact_stiffness: 1.0e5  # N/m per contact point
  contact_damping: 2.0e3    # N s/m per contact point
  surface_layer: 0.0005     # m
terrain:
  type: flat
initial_pose:
  base_xy: [0.0, 0.0]
  base_rpy_deg: [0.0, 0.0, 0.0]
  height_above_ground: 0.0
disturbances:
  - {start: 1.0, duration: 0.2, force: [20.0, 0.0, 0.0], torque: [0.0, 0.0, 0.0]}
  - {start: 3.0, duration: 0.2, force: [0.0, 20.0, 0.0], torque: [0.0, 0.0, 0.0]}
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3   # m, the paper's failure criterion
  stop_on_fall: true
height_scan:
  rate_hz: 25
  noise_std: 0.005
  dropout: 0.02
  seed: 7
lockstep:
  timeout_s: 5.0
  command_source: wbc
realtime:
  command_deadline_ms: 5
  grace_period_s: 0.05
  fallback_damping: 5.0
log:
  folder: logs/push_xy
  decimation: 1
