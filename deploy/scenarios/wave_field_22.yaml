# The paper's wave field at its slope: ridges across x whose steepest slope is ±22.0° (Fig. 3,
# Sec. IV-B: "the maximum slope the robot can traverse is ±22°"), walked at 0.4 m/s.
# h(x) = a (1 - cos(2 pi (x - x0) / lambda)), steepest slope atan(2 pi a / lambda):
# a = 0.0386 m at lambda = 0.6 m (the wavelength of wave_field.yaml, whose a = 0.05 m gives
# ±27.6°), so the two scenarios differ only in slope. 14 ridges = 8.4 m of waves for the
# issue's "no fall over at least 8 m".
name: wave_field_22
duration: 25.0
mode: lockstep
terrain:
  type: wave_field
  wave: {amplitude: 0.0386, wavelength: 0.6, start: 0.6, ridges: 14}
  extent: {x: [-2.0, 12.0], y: [-2.0, 2.0]}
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
  folder: logs/wave_field_22
