if(NOT TARGET stride::plant)
  return()
endif()
stride_add_benchmark(NAME bench_plant SOURCES bench_plant.cpp LIBS stride::plant stride::test_support)
