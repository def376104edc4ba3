# Perception tests: the estimator against the plant's ground truth, the node, the service over DDS.
if(NOT TARGET stride::perception_node)
  return()
endif()
if(TARGET stride::plant)
  stride_add_test(NAME test_perception_accuracy SOURCES test_perception_accuracy.cpp
                  LIBS stride::perception stride::plant KIND unit AREA perception TIMEOUT 300)
endif()
