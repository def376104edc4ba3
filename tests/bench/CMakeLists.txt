# One folder of Google Benchmark binaries per area.
stride_add_subdirectories(bus model qp plant wbc mpc planners perception)
