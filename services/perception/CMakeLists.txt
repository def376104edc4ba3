# stride::perception — the terrain estimator (elevation map, robust plane fits, the consumer-side
# plane selection; no messages, no bus), the node (messages in and out) and stride-perception.
if(NOT TARGET stride::model OR NOT TARGET stride::msg OR NOT TARGET stride::interface)
  message(STATUS "services/perception: stride::model or stride::msg not available, skipped")
  return()
endif()

add_library(stride_perception
  src/elevation_map.cpp
  src/surface_fit.cpp
  src/terrain_estimator.cpp
  src/terrain_planes.cpp
  src/settings.cpp)
add_library(stride::perception ALIAS stride_perception)
target_include_directories(stride_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_perception PUBLIC Eigen3::Eigen stride::app stride::interface)

# the node: messages in, messages out (plain logic, one gtest)
add_library(stride_perception_node node/src/node.cpp node/src/messages.cpp)
add_library(stride::perception_node ALIAS stride_perception_node)
target_include_directories(stride_perception_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node/include)
target_link_libraries(stride_perception_node
  PUBLIC stride::perception stride::interface stride::model stride::msg)

# the service: the node over stride::bus, and its thin main (the plant library only for the
# --ground-truth terrain)
if(TARGET stride::bus AND TARGET stride::plant)
  add_library(stride_perception_app STATIC app/run.cpp)
  add_library(stride::perception_app ALIAS stride_perception_app)
  target_include_directories(stride_perception_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app)
  target_link_libraries(stride_perception_app PUBLIC stride::perception_node stride::bus)
  add_executable(stride-perception app/main.cpp)
  target_link_libraries(stride-perception PRIVATE stride::perception_app stride::plant stride::app)
endif()

# developer tool: the estimator offline along a walking path over a scenario's terrain (CSV for
# tools/plot_walk.py); tools/walk_scan.hpp is also the scan driver of the tests and the benchmark
if(TARGET stride::plant)
  add_executable(stride-perception-walk tools/perception_walk.cpp)
  target_include_directories(stride-perception-walk PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools)
  target_link_libraries(stride-perception-walk PRIVATE stride::perception stride::plant stride::app)
  target_compile_definitions(stride-perception-walk PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}")
endif()
