# Stepping in place on flat ground (zero velocity, gait: step), 10 s.
name: step_in_place
duration: 10.0
mode: lockstep
terrain:
  type: flat
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0, gait: step}
height_scan:
  enabled: false
log:
  folder: logs/step_in_place
