# stride::planners — the reduced-model layer of the baseline planners (plain logic, no DDS).
add_library(stride_planners src/lip.cpp src/config.cpp)
add_library(stride::planners ALIAS stride_planners)
target_include_directories(stride_planners PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_planners PUBLIC stride::qp stride::app Eigen3::Eigen)
target_compile_definitions(stride_planners PUBLIC
  STRIDE_PLANNERS_CONFIG_DIR="${STRIDE_SOURCE_DIR}/deploy/config")

# the LIP closed loop the planners are tested on
add_library(stride_planners_sim src/lip_simulator.cpp)
add_library(stride::planners_sim ALIAS stride_planners_sim)
target_link_libraries(stride_planners_sim PUBLIC stride::planners)

# the node: RobotState/VelocityCommand in, LocomotionPlan out (model and messages, no bus)
if(TARGET stride::model AND TARGET stride::msg)
  add_library(stride_planners_node src/robot.cpp src/plan_message.cpp src/node.cpp)
  add_library(stride::planners_node ALIAS stride_planners_node)
  target_link_libraries(stride_planners_node PUBLIC stride::planners stride::model stride::msg
                                                    stride::math stride::interface)
endif()

# the app: the bus loop and main shared by stride-wmg and stride-hlip
if(TARGET stride::planners_node AND TARGET stride::bus)
  add_library(stride_planners_app src/app.cpp)
  add_library(stride::planners_app ALIAS stride_planners_app)
  target_link_libraries(stride_planners_app PUBLIC stride::planners_node stride::bus stride::app)
endif()
