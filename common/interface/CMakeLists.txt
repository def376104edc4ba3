# stride::interface: the one home of the protocol between stride's processes. The conversions
# between the bus messages (stride::msg) and the neutral types the controllers work on (measured
# state, joint command, velocity command, plan, gait state, terrain), time, and the gait state
# machine. No DDS here: the services' apps move the messages, their nodes call these.
add_library(stride_interface
  src/state.cpp
  src/command.cpp
  src/plan.cpp
  src/gait.cpp
  src/terrain.cpp
  src/lockstep.cpp
  src/planner_cycle.cpp)
add_library(stride::interface ALIAS stride_interface)
target_include_directories(stride_interface PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_interface PUBLIC stride::msg stride::model Eigen3::Eigen
                                       PRIVATE stride::app)
target_compile_features(stride_interface PUBLIC cxx_std_20)
