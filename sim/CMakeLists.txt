# stride::sim: the plant, planner and controller nodes in one process, no bus (stride-sim).
if(NOT TARGET stride::plant OR NOT TARGET stride::wbc OR NOT TARGET stride::mpc_node)
  message(STATUS "sim: plant, wbc or mpc not in this build; skipped")
  return()
endif()
add_library(stride_sim src/loop.cpp)
add_library(stride::sim ALIAS stride_sim)
target_include_directories(stride_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_sim PUBLIC stride::plant stride::wbc stride::mpc_node stride::baselines
  stride::perception_node)  # perception: optional in the loop (issue #12)
add_executable(stride-sim app/main.cpp)
target_link_libraries(stride-sim PRIVATE stride::sim stride::app)
