# The qp tests need the library (a partial STRIDE_ONLY build may leave common/qp out).
if(NOT TARGET stride_qp)
  return()
endif()

stride_add_test(NAME test_qp_solver SOURCES test_qp_solver.cpp LIBS stride::qp KIND unit AREA qp)
stride_add_test(NAME test_qp_files SOURCES test_qp_files.cpp LIBS stride::qp KIND unit AREA qp)

# A copy of the library compiled with EIGEN_RUNTIME_NO_MALLOC, so that any Eigen heap allocation
# inside solve() asserts (the production library is built without the check).
get_target_property(STRIDE_QP_SOURCES stride_qp SOURCES)
get_target_property(STRIDE_QP_DIR stride_qp SOURCE_DIR)
list(TRANSFORM STRIDE_QP_SOURCES PREPEND ${STRIDE_QP_DIR}/)
add_library(stride_qp_nomalloc STATIC ${STRIDE_QP_SOURCES})
target_include_directories(stride_qp_nomalloc PUBLIC ${STRIDE_QP_DIR}/include)
target_link_libraries(stride_qp_nomalloc PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(stride_qp_nomalloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(stride_qp_nomalloc PRIVATE -UNDEBUG)
stride_add_test(NAME test_qp_mpc_structure SOURCES test_qp_mpc_structure.cpp LIBS stride_qp_nomalloc
                KIND unit AREA qp)
target_compile_options(test_qp_mpc_structure PRIVATE -UNDEBUG)
stride_add_test(NAME test_qp_active_set SOURCES test_qp_active_set.cpp LIBS stride_qp_nomalloc
                KIND unit AREA qp)
target_compile_options(test_qp_active_set PRIVATE -UNDEBUG)

# the replay tool on a committed problem: exit code 0 means solved
add_test(NAME test_qp_tool_solve
         COMMAND stride-qp solve ${STRIDE_SOURCE_DIR}/tests/data/qp_mpc_midstance.json)
stride_label_test(test_qp_tool_solve unit qp)
add_test(NAME test_qp_tool_active_set
         COMMAND stride-qp solve ${STRIDE_SOURCE_DIR}/tests/data/qp_tsc_double_support.json --active-set)
set_tests_properties(test_qp_tool_active_set PROPERTIES PASS_REGULAR_EXPRESSION "dense active set \\([0-9]+ active constraints\\)\nstatus +solved")
stride_label_test(test_qp_tool_active_set unit qp)
# a missing file: exit code 2 (bad usage or file) and the one-line message naming it; a crash or
# any other exit code fails (the wrapper prints the code after the tool's output)
add_test(NAME test_qp_tool_bad_file
         COMMAND sh -c "\"$0\" solve \"$1\" 2>&1; echo \"exit code $?\""
                 $<TARGET_FILE:stride-qp> ${STRIDE_SOURCE_DIR}/tests/data/does_not_exist.json)
set_tests_properties(test_qp_tool_bad_file PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
                     "stride-qp: [^\n]*tests/data/does_not_exist.json: cannot open file\nexit code 2\n")
stride_label_test(test_qp_tool_bad_file unit qp)
stride_add_test(NAME test_qp_warm_start SOURCES test_qp_warm_start.cpp LIBS stride::qp KIND unit AREA qp)
stride_add_test(NAME test_qp_scaling SOURCES test_qp_scaling.cpp LIBS stride::qp KIND unit AREA qp)
stride_add_test(NAME test_qp_riccati SOURCES test_qp_riccati.cpp LIBS stride_qp_nomalloc
                KIND unit AREA qp)
target_compile_options(test_qp_riccati PRIVATE -UNDEBUG)
