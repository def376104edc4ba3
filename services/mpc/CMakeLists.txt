# stride_mpc: the orientation-aware MPC as a plain library (no DDS inside).
add_library(stride_mpc
  src/mpc.cpp
  src/reference.cpp
  src/settings.cpp
  src/srb_model.cpp)
add_library(stride::mpc ALIAS stride_mpc)
target_include_directories(stride_mpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_mpc PUBLIC stride::math stride::qp Eigen3::Eigen PRIVATE yaml-cpp)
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

# Conversions between library types and stride::msg (plain structs, no DDS).
if(TARGET stride::msg)
  add_library(stride_mpc_msg src/msg_conversion.cpp)
  add_library(stride::mpc_msg ALIAS stride_mpc_msg)
  target_link_libraries(stride_mpc_msg PUBLIC stride::mpc stride::msg)
endif()

# The service: the library wired to the bus, and its thin main.
if(TARGET stride::bus AND TARGET stride::model AND TARGET stride::msg)
  add_library(stride_mpc_service service/mpc_service.cpp)
  add_library(stride::mpc_service ALIAS stride_mpc_service)
  target_link_libraries(stride_mpc_service PUBLIC stride::mpc_msg stride::bus stride::model)
  add_executable(stride-mpc main.cpp)
  target_link_libraries(stride-mpc PRIVATE stride::mpc_service)
endif()
