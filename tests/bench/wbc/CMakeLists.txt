if(NOT TARGET stride::wbc)
  return()
endif()
stride_add_benchmark(NAME bench_wbc_tsc SOURCES bench_tsc.cpp LIBS stride::wbc)
