# Tests mirror the source tree. A folder joins as soon as it has a CMakeLists.txt.
stride_add_subdirectories(
  common/math common/model common/qp common/bus conformance
  plant services/perception services/mpc services/wbc services/planners viewer security integration
  reliability fuzz bench)
