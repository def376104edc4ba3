if(NOT TARGET stride_qp)
  return()
endif()

# The generator of the committed benchmark problems needs the robot model (the task-space QP is
# built from stride's URDF).
if(TARGET stride::model)
  add_library(stride_qp_benchmark_problems STATIC benchmark_problems.cpp)
  target_link_libraries(stride_qp_benchmark_problems PUBLIC stride::qp stride::model stride::math)
  add_executable(stride-qp-make-benchmarks make_qp_benchmark_problems.cpp)
  target_link_libraries(stride-qp-make-benchmarks PRIVATE stride_qp_benchmark_problems)
endif()

stride_add_benchmark(NAME bench_qp SOURCES bench_qp.cpp LIBS stride::qp)
