# stride::wmg — the walking motion generator of Herdt et al. 2010, plain library, and stride-wmg.
add_library(stride_wmg src/wmg.cpp src/settings.cpp)
add_library(stride::wmg ALIAS stride_wmg)
target_include_directories(stride_wmg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_wmg PUBLIC stride::planners stride::qp)
# stride-wmg: services/planners/CMakeLists.txt (it needs both baselines by name)
