# A drop from 5 cm onto flat ground (contact tuning check; see tests/plant and docs/plant.md).
name: drop_flat
duration: 2.0
mode: lockstep
terrain:
  type: flat
initial_pose:
  height_above_ground: 0.05
failure:
  torso_height_below: 0.3
log:
  folder: logs/drop_flat
