add_library(stride_qp
  src/problem.cpp
  src/dense_solver.cpp
  src/sparse_solver.cpp
  src/sparse_ldl.cpp
  src/riccati.cpp
  src/problem_file.cpp
  src/active_set_solver.cpp)
add_library(stride::qp ALIAS stride_qp)
target_include_directories(stride_qp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_qp PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_features(stride_qp PUBLIC cxx_std_20)

add_executable(stride-qp tools/stride_qp.cpp)
target_link_libraries(stride-qp PRIVATE stride::qp)
