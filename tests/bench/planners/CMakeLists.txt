if(TARGET stride::wmg AND TARGET stride::hlip)
  stride_add_benchmark(NAME bench_planners SOURCES bench_planners.cpp
                       LIBS stride::wmg stride::hlip stride::planners_sim)
endif()
