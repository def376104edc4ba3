if(NOT TARGET stride::wbc)
  return()
endif()
stride_add_benchmark(NAME bench_wbc_tsc SOURCES bench_tsc.cpp LIBS stride::wbc
                     stride::test_support)
if(TARGET bench_wbc_tsc)
  # the perturbed sweep is shared with the TSC tests
  target_include_directories(bench_wbc_tsc PRIVATE ${STRIDE_SOURCE_DIR}/tests/services/wbc)
endif()
