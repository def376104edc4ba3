# The paper's push (Sec. IV-C, Figs. 2 and 4) on the stepping robot: stepping in place at zero
# velocity, a wrench of Fx = -50 N and tau_y = +20 N m about the whole-body CoM from 1.0 s for
# 2.5 s; failure when the torso drops below 0.3 m; the run ends at 6.5 s.
name: push_paper_stepping
duration: 6.5
mode: lockstep
terrain:
  type: flat
disturbances:
  - {start: 1.0, duration: 2.5, force: [-50.0, 0.0, 0.0], torque: [0.0, 20.0, 0.0]}
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0, gait: step}
failure:
  torso_height_below: 0.3
  stop_on_fall: true
height_scan:
  enabled: false
log:
  folder: logs/push_paper_stepping
