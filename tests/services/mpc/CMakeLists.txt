stride_add_test(NAME test_mpc_formulation
  SOURCES test_formulation.cpp
  LIBS stride::mpc
  KIND unit AREA mpc TIMEOUT 120)

stride_add_test(NAME test_mpc_closed_loop
  SOURCES test_closed_loop.cpp
  LIBS stride::mpc_sim
  KIND integration AREA mpc TIMEOUT 300)
