stride_add_test(NAME test_math_rotation SOURCES test_rotation.cpp LIBS stride::math KIND unit AREA model)
# the line-foot contact wrench cone shared by the MPC and the wbc (the paper's Sec. III-F)
stride_add_test(NAME test_math_line_foot_cone SOURCES test_line_foot_cone.cpp LIBS stride::math
                KIND unit AREA mpc)
