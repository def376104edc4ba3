# The paper's persistent push (Sec. "Disturbance resistance"): standing on flat ground, a wrench of
# Fx = -50 N and tau_y = 20 N m at the torso CoM for 2.5 s; failure when the torso drops below 0.3 m.
name: push_paper
duration: 6.0
mode: lockstep
rates:
  physics_hz: 1000
  state_decimation: 1
  contact_decimation: 1
terrain:
  type: flat
disturbances:
  - {start: 1.0, duration: 2.5, force: [-50.0, 0.0, 0.0], torque: [0.0, 20.0, 0.0]}
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3
  stop_on_fall: true
lockstep:
  timeout_s: 5.0
  command_source: wbc
log:
  folder: logs/push_paper
