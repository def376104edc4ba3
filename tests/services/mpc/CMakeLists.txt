stride_add_test(NAME test_mpc_formulation
  SOURCES test_formulation.cpp
  LIBS stride::mpc
  KIND unit AREA mpc TIMEOUT 120)
