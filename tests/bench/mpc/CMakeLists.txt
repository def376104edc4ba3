if(TARGET stride::model)
  stride_add_benchmark(NAME bench_mpc SOURCES bench_mpc.cpp LIBS stride::mpc stride::mpc_sim stride::model)
endif()
