# The paper's wave field: sinusoidal ridges across x from x = 0.6 m, walked at 0.4 m/s.
# h(x) = a (1 - cos(2 pi (x - x0) / lambda)); a = 0.05 m, lambda = 0.6 m give slopes of +-27.6 deg
# (the paper's robot walked +-22 deg).
name: wave_field
duration: 15.0
mode: lockstep
rates:
  physics_hz: 1000
terrain:
  type: wave_field
  wave: {amplitude: 0.05, wavelength: 0.6, start: 0.6, ridges: 8}
  extent: {x: [-2.0, 8.0], y: [-2.0, 2.0]}
  resolution: 0.02
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
  - {time: 1.0, vx: 0.4, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3
height_scan:
  rate_hz: 25
  noise_std: 0.005
  dropout: 0.02
  seed: 7
log:
  folder: logs/wave_field
