# Perception tests: the estimator against the plant's ground truth, the node, the service over DDS.
if(NOT TARGET stride::perception_node)
  return()
endif()
# the walking scan driver (tools/walk_scan.hpp) and the plant's message conversions
include_directories(${STRIDE_SOURCE_DIR}/services/perception/tools)
if(TARGET stride::plant)
  stride_add_test(NAME test_perception_accuracy SOURCES test_perception_accuracy.cpp
                  LIBS stride::perception stride::test_support stride::plant KIND unit AREA perception TIMEOUT 300)
endif()
stride_add_test(NAME test_perception_map SOURCES test_perception_map.cpp
                LIBS stride::perception stride::test_support KIND unit AREA perception TIMEOUT 60)
stride_add_test(NAME test_perception_fit SOURCES test_perception_fit.cpp
                LIBS stride::perception stride::test_support KIND unit AREA perception TIMEOUT 60)
stride_add_test(NAME test_perception_planes SOURCES test_perception_planes.cpp
                LIBS stride::perception stride::test_support KIND unit AREA perception TIMEOUT 60)
stride_add_test(NAME test_perception_settings SOURCES test_perception_settings.cpp
                LIBS stride::perception stride::test_support KIND unit AREA perception TIMEOUT 60)
if(TARGET stride::plant)
  stride_add_test(NAME test_perception_node SOURCES test_perception_node.cpp
                  LIBS stride::perception_node stride::test_support stride::plant KIND unit AREA perception
                  TIMEOUT 120)
endif()
if(TARGET stride::plant)
  # a separate binary: it interposes malloc to prove the update does not allocate
  stride_add_test(NAME test_perception_no_alloc SOURCES test_perception_no_alloc.cpp
                  LIBS stride::perception_node stride::plant stride::test_support KIND unit
                  AREA perception TIMEOUT 60)
endif()
if(TARGET stride::perception_app AND TARGET stride::plant)
  stride_add_test(NAME test_perception_service_inproc SOURCES test_perception_service_inproc.cpp
                  LIBS stride::perception_app stride::test_support stride::plant KIND integration AREA perception
                  TIMEOUT 60)
endif()
# stride-plant and stride-perception as processes over Fast DDS and Cyclone DDS (domains 200, 201)
if(TARGET stride-perception AND TARGET stride-plant)
  stride_add_test(NAME test_perception_dds SOURCES test_perception_dds.cpp
                  LIBS stride::bus stride::test_support stride::model stride::plant KIND integration AREA perception
                  TIMEOUT 180)
  add_dependencies(test_perception_dds stride-perception stride-plant)
endif()
if(TARGET stride-perception)
  stride_add_test(NAME test_perception_cli SOURCES test_perception_cli.cpp KIND unit AREA perception
                  TIMEOUT 60)
  add_dependencies(test_perception_cli stride-perception)
endif()
