# Tests mirror the source tree. A folder joins as soon as it has a CMakeLists.txt.
add_subdirectory(support)
stride_add_subdirectories(
  common/math common/model common/qp common/bus common/app common/interface conformance
  plant services/perception services/mpc services/wbc services/planners viewer security experiments
  integration reliability fuzz bench)
