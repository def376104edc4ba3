# Random blocks up to 2 cm high in two patches ahead of the robot (seeded: the same every run).
name: rough_patches
duration: 10.0
mode: lockstep
terrain:
  type: rough
  seed: 42
  patches:
    - {x: [0.5, 2.0], y: [-0.6, 0.6], max_height: 0.02, cell: 0.08}
    - {x: [2.5, 4.0], y: [-0.6, 0.6], max_height: 0.03, cell: 0.10}
  extent: {x: [-2.0, 6.0], y: [-2.0, 2.0]}
  resolution: 0.02
velocity_commands:
  - {time: 0.0, vx: 0.0, vy: 0.0, yaw_rate: 0.0}
  - {time: 1.0, vx: 0.3, vy: 0.0, yaw_rate: 0.0}
failure:
  torso_height_below: 0.3
log:
  folder: logs/rough_patches
