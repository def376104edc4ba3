add_library(stride_math INTERFACE)
add_library(stride::math ALIAS stride_math)
target_include_directories(stride_math INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_math INTERFACE Eigen3::Eigen)
