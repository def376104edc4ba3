# Walking on flat ground with vx = 0.0 m/s, vy = 0.2 m/s, yaw rate 0.0 rad/s for 12 s (issue #11).
name: walk_sideways
duration: 12
mode: lockstep
terrain:
  type: flat
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.2, yaw_rate: 0.0}
height_scan:
  enabled: false
log:
  folder: logs/walk_sideways
