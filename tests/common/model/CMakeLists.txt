# Unit tests of stride::model on the real URDF (see each test's header comment for what it asserts).
stride_add_test(NAME test_model_loading SOURCES test_model_loading.cpp
                LIBS stride::model stride::test_support KIND unit AREA model)
stride_add_test(NAME test_model_kinematics SOURCES test_kinematics.cpp
                LIBS stride::model KIND unit AREA model)
stride_add_test(NAME test_model_dynamics SOURCES test_dynamics.cpp
                LIBS stride::model KIND unit AREA model)

# The no-allocation test compiles the library's sources itself, with Eigen's malloc guard on and
# assertions enabled (Release defines NDEBUG, which would silence the guard).
get_target_property(STRIDE_MODEL_SOURCES stride_model SOURCES)
get_target_property(STRIDE_MODEL_SOURCE_DIR stride_model SOURCE_DIR)
list(TRANSFORM STRIDE_MODEL_SOURCES PREPEND ${STRIDE_MODEL_SOURCE_DIR}/)
stride_add_test(NAME test_model_no_malloc SOURCES test_no_malloc.cpp ${STRIDE_MODEL_SOURCES}
                LIBS Eigen3::Eigen PkgConfig::URDFDOM PkgConfig::STRIDE_TINYXML KIND unit AREA model)
target_include_directories(test_model_no_malloc PRIVATE ${STRIDE_MODEL_SOURCE_DIR}/include)
target_compile_definitions(test_model_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC
  STRIDE_MODEL_SOURCE_PATH="${STRIDE_MODEL_SOURCE_DIR}/robots/mit_humanoid.urdf")
target_compile_options(test_model_no_malloc PRIVATE -UNDEBUG)

# The stride-model tool, run as a user would (it must be built first).
stride_add_test(NAME test_model_tool SOURCES test_model_tool.cpp
                LIBS stride::model nlohmann_json::nlohmann_json KIND unit AREA model)
add_dependencies(test_model_tool stride-model)
