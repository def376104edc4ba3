stride_add_test(NAME test_mpc_formulation
  SOURCES test_formulation.cpp
  LIBS stride::mpc stride::test_support
  KIND unit AREA mpc TIMEOUT 120)

stride_add_test(NAME test_mpc_closed_loop
  SOURCES test_closed_loop.cpp
  LIBS stride::mpc_sim stride::test_support
  KIND integration AREA mpc TIMEOUT 300)

if(TARGET stride::mpc_node)
  stride_add_test(NAME test_mpc_messages
    SOURCES test_messages.cpp
    LIBS stride::mpc_node stride::test_support
    KIND unit AREA mpc TIMEOUT 60)
  stride_add_test(NAME test_mpc_node
    SOURCES test_node.cpp
    LIBS stride::mpc_node stride::test_support
    KIND unit AREA mpc TIMEOUT 60)
endif()

stride_add_test(NAME test_mpc_no_alloc
  SOURCES test_no_alloc.cpp
  LIBS stride::mpc_sim stride::test_support
  KIND unit AREA mpc TIMEOUT 60)

stride_add_test(NAME test_mpc_riccati
  SOURCES test_mpc_riccati.cpp
  LIBS stride::mpc_sim stride::test_support
  KIND unit AREA mpc TIMEOUT 120)
target_include_directories(test_mpc_riccati PRIVATE ${STRIDE_SOURCE_DIR}/tests/bench/mpc)

stride_add_test(NAME test_mpc_delay_compensation
  SOURCES test_delay_compensation.cpp
  LIBS stride::mpc_sim stride::test_support
  KIND unit AREA mpc TIMEOUT 60)

stride_add_test(NAME test_mpc_warm_start
  SOURCES test_warm_start.cpp
  LIBS stride::mpc
  KIND unit AREA mpc TIMEOUT 30)
