if(NOT TARGET stride::interface)
  return()
endif()
stride_add_test(NAME test_interface_conversions SOURCES test_conversions.cpp
                LIBS stride::interface KIND unit AREA bus)
stride_add_test(NAME test_interface_gait SOURCES test_gait.cpp LIBS stride::interface
                KIND unit AREA wbc)
stride_add_test(NAME test_interface_plant_run SOURCES test_plant_run.cpp LIBS stride::interface
                KIND unit AREA wbc)
