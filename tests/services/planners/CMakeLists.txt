stride_add_test(NAME test_planners_hlip
  SOURCES test_hlip.cpp
  LIBS stride::hlip stride::planners_sim
  KIND unit AREA planners TIMEOUT 120)

stride_add_test(NAME test_planners_wmg
  SOURCES test_wmg.cpp
  LIBS stride::wmg stride::planners_sim
  KIND unit AREA planners TIMEOUT 240)
