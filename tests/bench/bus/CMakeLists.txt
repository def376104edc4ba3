# tests/bench/bus: latency of stride::bus over loopback (a ping-pong binary: the two ends must be
# separate processes, which Google Benchmark's single-process loop does not model).
#   build/bin/stride-bench-bus-latency [--count N] [--rate HZ] [--pairs ...] [--shm off|on|both]
#                                      [--deadline table|vendor|none] [--repeat R] [--json FILE]
# Figures and the command are in docs/conformance.md ("Latency") and docs/benchmarks.md.
if(STRIDE_BUILD_BENCHMARKS)
  add_executable(stride-bench-bus-latency bus_latency.cpp)
  target_link_libraries(stride-bench-bus-latency PRIVATE stride::bus)
  # the profiles --shm switches between (as stride::bus finds them)
  target_compile_definitions(stride-bench-bus-latency PRIVATE
    STRIDE_DEFAULT_PROFILE_DIR="${STRIDE_SOURCE_DIR}/deploy/profiles")
endif()
# the link-fault layer's cost per LocomotionPlan (docs/benchmarks.md, "Link faults")
stride_add_benchmark(NAME bench_faults SOURCES bench_faults.cpp LIBS stride::bus_faults)
