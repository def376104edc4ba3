if(NOT TARGET stride::app)
  return()
endif()
stride_add_test(NAME test_app_config SOURCES test_config.cpp LIBS stride::app KIND unit AREA bus)
