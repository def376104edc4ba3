# stride::wbc — the whole-body task-space controller (plain logic, no DDS) and the stride-wbc service.
if(NOT TARGET stride::model OR NOT TARGET stride::qp OR NOT TARGET stride::msg)
  message(STATUS "services/wbc: stride::model, stride::qp or stride::msg not available, skipped")
  return()
endif()

add_library(stride_wbc
  src/settings.cpp
  src/swing_trajectory.cpp
  src/tsc.cpp
  src/plan_reference.cpp
  src/node.cpp
  src/wrench_observer.cpp)
add_library(stride::wbc ALIAS stride_wbc)
target_include_directories(stride_wbc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_wbc PUBLIC stride::model stride::qp stride::math stride::msg
                                        stride::interface stride::app Eigen3::Eigen)

# the service: a thin main over stride::bus
if(TARGET stride::bus)
  add_library(stride_wbc_app STATIC app/run.cpp)
  add_library(stride::wbc_app ALIAS stride_wbc_app)
  target_include_directories(stride_wbc_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app)
  target_link_libraries(stride_wbc_app PUBLIC stride::wbc stride::bus stride::bus_faults)
  add_executable(stride-wbc app/main.cpp)
  target_link_libraries(stride-wbc PRIVATE stride::wbc_app)
endif()
