# The paper's two baseline planners (Sec. IV-C): Herdt et al. 2010 (wmg) and Xiong & Ames 2022
# (hlip), on a shared reduced-model layer (common).
stride_add_subdirectories(common wmg hlip)

# both by name, for stride-sim and the apps
if(TARGET stride::wmg AND TARGET stride::hlip AND TARGET stride::planners_node)
  add_library(stride_baselines baselines/src/baselines.cpp)
  add_library(stride::baselines ALIAS stride_baselines)
  target_include_directories(stride_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/baselines/include)
  target_link_libraries(stride_baselines PUBLIC stride::planners_node PRIVATE stride::wmg
                                                                              stride::hlip)
  foreach(name wmg hlip)
    add_executable(stride-${name} ${name}/app/main.cpp)
    target_link_libraries(stride-${name} PRIVATE stride::baselines stride::planners_app)
  endforeach()
endif()
