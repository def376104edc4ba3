if(NOT TARGET stride::wbc)
  return()
endif()
stride_add_test(NAME test_wbc_settings SOURCES test_settings.cpp LIBS stride::wbc KIND unit AREA wbc)
stride_add_test(NAME test_wbc_contact_wrench_cone SOURCES test_contact_wrench_cone.cpp
                LIBS stride::wbc KIND unit AREA wbc)
stride_add_test(NAME test_wbc_swing_and_plan SOURCES test_swing_and_plan.cpp LIBS stride::wbc
                KIND unit AREA wbc)
stride_add_test(NAME test_wbc_tsc SOURCES test_tsc.cpp LIBS stride::wbc KIND unit AREA wbc)
# a separate binary: it interposes malloc to prove the tick does not allocate
stride_add_test(NAME test_wbc_no_allocation SOURCES test_no_allocation.cpp LIBS stride::wbc
                KIND unit AREA wbc)
stride_add_test(NAME test_wbc_service SOURCES test_service.cpp LIBS stride::wbc KIND unit AREA wbc)
