stride_add_test(NAME test_math_rotation SOURCES test_rotation.cpp LIBS stride::math KIND unit AREA model)
