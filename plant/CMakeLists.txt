# plant/: the MIT Humanoid in ODE. stride_plant is the functional core (physics, terrains, sensors,
# scenario files, logging; no DDS); stride-plant is the thin service main that wires it to the bus.
if(NOT TARGET stride::model)
  message(STATUS "plant: stride::model is not in this build; skipping stride_plant")
  return()
endif()

add_library(stride_plant STATIC
  src/terrain.cpp
  src/plant.cpp
  src/scenario.cpp
  src/height_scanner.cpp
  src/scenario_run.cpp
  src/node.cpp)
add_library(stride::plant ALIAS stride_plant)
target_include_directories(stride_plant PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(stride_plant
  PUBLIC stride::model stride::math stride::app stride::interface stride::msg Eigen3::Eigen
  PRIVATE PkgConfig::ODE nlohmann_json::nlohmann_json)
target_compile_definitions(stride_plant PUBLIC STRIDE_PLANT_SCENARIO_DIR="${STRIDE_SOURCE_DIR}/deploy/scenarios")

if(TARGET stride::bus)
  add_library(stride_plant_io STATIC app/service.cpp)
  add_library(stride::plant_io ALIAS stride_plant_io)
  target_include_directories(stride_plant_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app)
  target_link_libraries(stride_plant_io PUBLIC stride::plant stride::bus stride::msg)
  add_executable(stride-plant app/main.cpp)
  target_link_libraries(stride-plant PRIVATE stride::plant_io)
else()
  message(STATUS "plant: stride::bus is not in this build; skipping the stride-plant service")
endif()
