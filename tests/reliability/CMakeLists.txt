# tests/reliability: the stack under faults and hostile input (issue #16, docs/reliability.md).
#
#   reliability.shared_multicast           one Fast DDS writer, two Cyclone readers with the
#                                          shipped profiles, 3 runs: no process dies (Fast DDS
#                                          2.9.1 aborted here before the profile fix)
#   reliability.shared_multicast_canary    the same with Cyclone multicast data locators: the Fast
#                                          DDS writer must still abort, else the workaround can go
#   reliability.hostile_joint_command.<v>  stride-rogue floods a lone realtime plant with hostile
#                                          JointCommands: every applied torque finite, in limits
#   conformance.mix.<plant>_<mpc>_<wbc>    stride-plant, stride-mpc and stride-wbc on each vendor
#                                          mix, with a Fast DDS and a Cyclone observer joining and
#                                          leaving mid-run: no process dies
#
# Domain ids: this folder owns 70..79 (kReliability in common/bus/include/stride/bus/
# test_domains.hpp; table in docs/bus.md): 70 the shared-multicast pair (one at a time, by
# RESOURCE_LOCK), 71..78 the eight mixes, 79 the rogue participant.

set(reliability_bin $<TARGET_FILE_DIR:stride-topic>)

foreach(mode shipped canary)
  set(test_name reliability.shared_multicast)
  set(profile shipped)
  if(mode STREQUAL canary)
    set(test_name reliability.shared_multicast_canary)
    set(profile multicast)
  endif()
  add_test(NAME ${test_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shared_multicast.sh ${reliability_bin} 70
                   ${profile} 3)
  stride_label_test(${test_name} conformance bus)
  # measured: 14 s for 3 runs (shipped), 5 s (canary, stops at the first abort)
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 40 RESOURCE_LOCK stride_domain_70)
endforeach()

set(mix_domain 71)
foreach(plant_vendor fast cyclone)
  foreach(mpc_vendor fast cyclone)
    foreach(wbc_vendor fast cyclone)
      set(test_name conformance.mix.plant_${plant_vendor}_mpc_${mpc_vendor}_wbc_${wbc_vendor})
      add_test(NAME ${test_name}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_mix.sh ${reliability_bin} ${mix_domain}
                       ${plant_vendor} ${mpc_vendor} ${wbc_vendor})
      stride_label_test(${test_name} conformance bus)
      # measured: 13-18 s each at load 14-20 (10 s of run, start and stop), 35 s at load 23;
      # run_mix.sh stops a hung run after 60 s
      set_tests_properties(${test_name} PROPERTIES TIMEOUT 90)
      math(EXPR mix_domain "${mix_domain} + 1")
    endforeach()
  endforeach()
endforeach()

# The rogue participant: hostile JointCommands into a lone realtime plant on each vendor; every
# applied torque must stay finite and within its effort limit (hostile_input.sh).
add_executable(stride-rogue rogue.cpp)
target_link_libraries(stride-rogue PRIVATE stride::bus stride_idl_cyclone)
foreach(vendor fast cyclone)
  set(test_name reliability.hostile_joint_command.${vendor})
  add_test(NAME ${test_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input.sh ${reliability_bin} 79 ${vendor})
  stride_label_test(${test_name} integration plant)
  # measured: 6 s each
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 40 RESOURCE_LOCK stride_domain_79)
endforeach()
