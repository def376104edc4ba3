stride_add_test(NAME test_qp_solver SOURCES test_qp_solver.cpp LIBS stride::qp KIND unit AREA qp)
