stride_add_test(NAME test_planners_hlip
  SOURCES test_hlip.cpp
  LIBS stride::hlip stride::planners_sim
  KIND unit AREA planners TIMEOUT 120)

stride_add_test(NAME test_planners_wmg
  SOURCES test_wmg.cpp
  LIBS stride::wmg stride::planners_sim
  KIND unit AREA planners TIMEOUT 240)

if(TARGET stride::planners_node AND TARGET stride::wbc)
  stride_add_test(NAME test_planners_node
    SOURCES test_planner_node.cpp
    LIBS stride::planners_node stride::test_support stride::wmg stride::hlip stride::wbc
    KIND unit AREA planners TIMEOUT 120)
endif()

# the apps as processes over real DDS (domains 205-208 of the planners range)
if(TARGET stride::contract AND TARGET stride-wmg AND TARGET stride-hlip)
  stride_add_test(NAME test_planners_apps
    SOURCES test_planner_apps.cpp
    LIBS stride::contract stride::test_support stride::model
    KIND integration AREA planners TIMEOUT 180)
  add_dependencies(test_planners_apps stride-wmg stride-hlip)
endif()

stride_add_test(NAME test_planners_no_alloc
  SOURCES test_no_alloc.cpp
  LIBS stride::wmg stride::hlip stride::test_support
  KIND unit AREA planners TIMEOUT 60)
