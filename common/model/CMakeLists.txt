# stride::model: the robot description (stride's URDF through urdfdom) and rigid-body dynamics.
# urdfdom 3.0 parses with TinyXML 1; we use it too, for the file order of joints and strict checks
pkg_check_modules(STRIDE_TINYXML REQUIRED IMPORTED_TARGET GLOBAL tinyxml)

add_library(stride_model
  src/load_robot_model.cpp
  src/algorithms.cpp)
add_library(stride::model ALIAS stride_model)
target_include_directories(stride_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_model PUBLIC Eigen3::Eigen PRIVATE PkgConfig::URDFDOM PkgConfig::STRIDE_TINYXML)
target_compile_definitions(stride_model
  PRIVATE STRIDE_MODEL_SOURCE_PATH="${CMAKE_CURRENT_SOURCE_DIR}/robots/mit_humanoid.urdf")
target_compile_features(stride_model PUBLIC cxx_std_20)

add_subdirectory(tools)
