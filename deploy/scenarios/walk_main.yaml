# The main job (deploy/run.sh): stand, then walk at the paper's 0.4 m/s on flat ground for 10 s.
name: walk_main
duration: 10.0
mode: lockstep
terrain:
  type: flat
velocity_commands:
  - {time: 0.0, vx: 0.4, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3
  stop_on_fall: true
height_scan:
  enabled: false
log:
  folder: logs/walk_main
