# stride_mpc: the orientation-aware MPC as a plain library (no DDS inside).
add_library(stride_mpc
  src/delay_compensation.cpp
  src/mpc.cpp
  src/reference.cpp
  src/settings.cpp
  src/srb_model.cpp
  src/warm_start.cpp)
add_library(stride::mpc ALIAS stride_mpc)
target_include_directories(stride_mpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_mpc PUBLIC stride::math stride::qp stride::app Eigen3::Eigen)
target_compile_definitions(stride_mpc PUBLIC STRIDE_MPC_CONFIG_DIR="${STRIDE_SOURCE_DIR}/deploy/config")
# M and I come from the robot model when common/model is part of the build.
if(TARGET stride::model)
  target_sources(stride_mpc PRIVATE src/model_from_robot.cpp)
  target_link_libraries(stride_mpc PUBLIC stride::model)
  target_compile_definitions(stride_mpc PUBLIC STRIDE_MPC_HAS_MODEL=1)
endif()

# The nonlinear SRBM simulator and the closed loop used by tests, tools and benchmarks.
add_library(stride_mpc_sim src/srb_simulator.cpp)
add_library(stride::mpc_sim ALIAS stride_mpc_sim)
target_link_libraries(stride_mpc_sim PUBLIC stride::mpc)

if(TARGET stride::model)
  add_executable(stride-mpc-write-qp tools/write_mpc_qp.cpp)
  target_link_libraries(stride-mpc-write-qp PRIVATE stride::mpc stride::model)
endif()

# The node: the planner with messages in and out, no bus (stride::interface converts them).
if(TARGET stride::msg AND TARGET stride::interface AND TARGET stride::model AND TARGET stride::perception)
  add_library(stride_mpc_node src/node.cpp src/plan_conversion.cpp)
  add_library(stride::mpc_node ALIAS stride_mpc_node)
  target_link_libraries(stride_mpc_node PUBLIC stride::mpc stride::interface stride::msg stride::model)
  # terrain_source estimate: perception's plane selection (landing -> stance -> fallback)
  target_link_libraries(stride_mpc_node PUBLIC stride::perception)
endif()

# The app: the node on the bus, and its main.
if(TARGET stride::bus AND TARGET stride::mpc_node)
  add_executable(stride-mpc app/main.cpp)
  target_link_libraries(stride-mpc PRIVATE stride::mpc_node stride::bus stride::app)
endif()
