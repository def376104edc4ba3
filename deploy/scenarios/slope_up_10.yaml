# A 10° ramp up: flat to x = 1.0 m, then rising at 10° along +x, walked at 0.3 m/s (issue 12:
# "a 10° ramp up and down at 0.3 m/s, with no fall"; slope_down_10.yaml is the way down).
name: slope_up_10
duration: 15.0
mode: lockstep
terrain:
  type: slope
  slope: {angle_deg: 10.0, axis: x, start: 1.0}
  extent: {x: [-2.0, 8.0], y: [-2.0, 2.0]}
  resolution: 0.02
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
  - {time: 1.0, vx: 0.3, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3
height_scan:
  rate_hz: 25
  noise_std: 0.005
  dropout: 0.02
  seed: 7
log:
  folder: logs/slope_up_10
