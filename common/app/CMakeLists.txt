# stride::app: what every service's app layer shares: one YAML reader and error format
# (config.hpp), the exit codes, the stop signal and the command-line helpers.
add_library(stride_app src/config.cpp src/cli.cpp)
add_library(stride::app ALIAS stride_app)
target_include_directories(stride_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_app PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_features(stride_app PUBLIC cxx_std_20)
target_compile_definitions(stride_app PRIVATE STRIDE_APP_CONFIG_DIR="${STRIDE_SOURCE_DIR}/deploy/config")
