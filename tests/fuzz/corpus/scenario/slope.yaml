# A ramp: flat up to x = 1.0 m, then rising at 10 deg along +x (a rotation about the world y axis).
name: slope
duration: 12.0
mode: lockstep
terrain:
  type: slope
  slope: {angle_deg: 10.0, axis: x, start: 1.0}
  extent: {x: [-2.0, 8.0], y: [-2.0, 2.0]}
  resolution: 0.05
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
  - {time: 1.0, vx: 0.3, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3
log:
  folder: logs/slope
