# stride::hlip — H-LIP stepping (Xiong & Ames 2022), plain library, and the stride-hlip service.
add_library(stride_hlip src/hlip.cpp src/settings.cpp)
add_library(stride::hlip ALIAS stride_hlip)
target_include_directories(stride_hlip PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_hlip PUBLIC stride::planners)
# stride-hlip: services/planners/CMakeLists.txt (it needs both baselines by name)
