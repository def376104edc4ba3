# Start and stop (issue #11): standing for 1 s, then 0.4 m/s for 6 s, then zero velocity: the gait
# steps in place (gait.yaml stop.after_steps) and stands in double support again.
name: start_stop
duration: 12.0
mode: lockstep
terrain:
  type: flat
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
  - {time: 1.0, vx: 0.4, vy: 0.0, yaw_rate: 0.0}
  - {time: 7.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
height_scan:
  enabled: false
log:
  folder: logs/start_stop
