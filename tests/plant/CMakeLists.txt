# Plant tests: the real URDF, real ODE; each runs in a few seconds.
if(NOT TARGET stride::plant)
  return()
endif()
stride_add_test(NAME test_plant_physics SOURCES test_plant_physics.cpp
                LIBS stride::plant KIND unit AREA plant TIMEOUT 120)
