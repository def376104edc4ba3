# stride-model tool (added below)
