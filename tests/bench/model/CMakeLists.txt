# Google Benchmark of stride::model on the real 24-DoF MIT Humanoid model.
stride_add_benchmark(NAME bench_model SOURCES bench_model.cpp LIBS stride::model)
