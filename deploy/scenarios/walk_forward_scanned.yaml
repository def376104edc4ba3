# walk_forward with the plant's height scanner on (its defaults, as in wave_field_22): flat ground
# at 0.4 m/s for perception in the loop, e.g. tests/integration/test_terrain_walking.cpp, where
# perception is frozen mid-walk and the MPC walks on its fallback plane (issue #12).
name: walk_forward_scanned
duration: 20.0
mode: lockstep
terrain:
  type: flat
velocity_commands:
  - {time: 0.0, vx: 0.4, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3
  stop_on_fall: true
height_scan:
  rate_hz: 25
  noise_std: 0.005
  dropout: 0.02
  seed: 7
log:
  folder: logs/walk_forward_scanned
