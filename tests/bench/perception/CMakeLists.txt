# tests/bench/perception: one estimator update and the scan-to-estimate latency across processes.
if(NOT TARGET stride::perception_node OR NOT TARGET stride::plant)
  return()
endif()
stride_add_benchmark(NAME bench_perception SOURCES bench_perception.cpp
                     LIBS stride::perception_node stride::plant stride::bus)
if(TARGET bench_perception)
  target_include_directories(bench_perception PRIVATE ${STRIDE_SOURCE_DIR}/services/perception/tools)
  target_compile_definitions(bench_perception PRIVATE STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(TARGET stride-perception)
    add_dependencies(bench_perception stride-perception)
  endif()
endif()
