# Plant tests: the real URDF, real ODE; each runs in a few seconds.
if(NOT TARGET stride::plant)
  return()
endif()
stride_add_test(NAME test_plant_physics SOURCES test_plant_physics.cpp
                LIBS stride::plant stride::test_support KIND unit AREA plant TIMEOUT 120)
stride_add_test(NAME test_plant_terrain SOURCES test_plant_terrain.cpp
                LIBS stride::plant stride::test_support KIND unit AREA plant TIMEOUT 120)
stride_add_test(NAME test_plant_scenario SOURCES test_plant_scenario.cpp
                LIBS stride::plant stride::test_support nlohmann_json::nlohmann_json KIND unit AREA plant TIMEOUT 120)
if(TARGET stride::plant_io)
  stride_add_test(NAME test_plant_service SOURCES test_plant_service.cpp
                  LIBS stride::plant_io stride::test_support nlohmann_json::nlohmann_json KIND integration AREA plant
                  TIMEOUT 120)
endif()
stride_add_test(NAME test_plant_node SOURCES test_plant_node.cpp LIBS stride::plant stride::test_support KIND unit
                AREA plant TIMEOUT 60)
