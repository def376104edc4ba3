# Forward walking on flat ground at the paper's 0.4 m/s for 20 s (issue #11's main walking test).
# The robot starts standing; the command starts the gait (weight shift, then single support).
name: walk_forward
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
  enabled: false
log:
  folder: logs/walk_forward
