# Full-body walking over DDS (issue #11): plant, MPC and whole-body controller as processes.
if(NOT TARGET stride-plant OR NOT TARGET stride-mpc OR NOT TARGET stride-wbc)
  return()
endif()
add_executable(test_walking test_walking.cpp)
target_link_libraries(test_walking PRIVATE stride::bus stride::test_support GTest::gtest
                                           GTest::gtest_main)
target_compile_definitions(test_walking PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                                STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_walking stride-plant stride-mpc stride-wbc)
# one ctest entry per case, so that ctest -j runs them side by side (each has its own domain)
foreach(case IN ITEMS ForwardAtThePapersSpeedForTwentySeconds SidewaysBackwardAndTurning
                      StartsFromStandingAndStopsStanding SurvivesThePapersPushWhileStepping
                      TheTaskSpaceControllerAloneFallsUnderThePapersPush
                      MixedVendorsPlantOnFastDdsPlannerAndControllerOnCyclone
                      TwoLockstepRunsAreByteIdentical RealtimeModeWalksTwentySeconds)
  add_test(NAME walking.${case} COMMAND test_walking --gtest_filter=Walking.${case})
  stride_label_test(walking.${case} integration wbc)
  set_tests_properties(walking.${case} PROPERTIES TIMEOUT 600)
endforeach()
# realtime is paced by the wall clock: it runs alone
set_tests_properties(walking.RealtimeModeWalksTwentySeconds PROPERTIES RUN_SERIAL TRUE)

# plans lost mid-walk over DDS: the MPC killed and restarted, realtime and lockstep
# (tests/integration/test_plan_loss.cpp, docs/reliability.md "Plans lost")
add_executable(test_plan_loss test_plan_loss.cpp)
target_link_libraries(test_plan_loss PRIVATE stride::bus stride::test_support GTest::gtest
                                             GTest::gtest_main)
target_compile_definitions(test_plan_loss PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                                  STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_plan_loss stride-plant stride-mpc stride-wbc stride-link-faults)
foreach(case IN ITEMS PlanLoss.RealtimeMpcKilledMidWalkTheRobotStandsAndWalksAgainAfterItsRestart
                      PlanLoss.LockstepMpcKilledThePlantStepsOnWithoutItsAckAndTheRobotStands
                      PlanLink.WalksWithTheMpcBehindTwentyMillisecondsAndTenPercentLoss
                      PlanLink.BeyondThePlanTimeoutTheRobotStandsAndSaysWhy)
  string(REPLACE "PlanLoss." "plan_loss." test_name ${case})
  string(REPLACE "PlanLink." "plan_link." test_name ${test_name})
  add_test(NAME ${test_name} COMMAND test_plan_loss --gtest_filter=${case})
  stride_label_test(${test_name} integration mpc)
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 300)
endforeach()
# realtime is paced by the wall clock: it runs alone
set_tests_properties(plan_loss.RealtimeMpcKilledMidWalkTheRobotStandsAndWalksAgainAfterItsRestart
                     PROPERTIES RUN_SERIAL TRUE)

# delay compensation behind a 250 ms plan link, lockstep (tests/integration/test_delay_compensation.cpp,
# docs/reliability.md "Delay compensation"): with it the robot walks, without it it falls
add_executable(test_delay_compensation test_delay_compensation.cpp)
target_link_libraries(test_delay_compensation PRIVATE stride::bus stride::test_support GTest::gtest
                                                      GTest::gtest_main)
target_compile_definitions(test_delay_compensation PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                                           STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_delay_compensation stride-plant stride-mpc stride-wbc stride-link-faults)
foreach(case IN ITEMS WithItTheRobotWalksBehindTheDelay WithoutItTheWalkBehindTheSameDelayFails)
  add_test(NAME delay_compensation.${case}
           COMMAND test_delay_compensation --gtest_filter=DelayCompensation.${case})
  stride_label_test(delay_compensation.${case} integration mpc)
  set_tests_properties(delay_compensation.${case} PROPERTIES TIMEOUT 300)
endforeach()

# services killed mid-walk over DDS, realtime: the controller (held, damped, restarted) and the
# plant (the others degrade, stop cleanly, start over with a new plant); docs/reliability.md
add_executable(test_service_kill test_service_kill.cpp)
target_link_libraries(test_service_kill PRIVATE stride::bus stride::model stride::test_support
                                                GTest::gtest GTest::gtest_main)
target_compile_definitions(test_service_kill PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                                     STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_service_kill stride-plant stride-mpc stride-wbc)
foreach(case IN ITEMS RealtimeWbcKilledMidWalkThePlantHoldsThenDampsAndTheControllerComesBack
                      RealtimePlantKilledTheOthersDegradeStopCleanlyAndWalkAgainOnANewPlant)
  add_test(NAME service_kill.${case} COMMAND test_service_kill --gtest_filter=ServiceKill.${case})
  stride_label_test(service_kill.${case} integration wbc)
  # realtime is paced by the wall clock: it runs alone
  set_tests_properties(service_kill.${case} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()

# The baselines on the full robot (issue #13): plant, WMG or H-LIP, and the whole-body controller.
if(TARGET stride-wmg AND TARGET stride-hlip)
  add_executable(test_baselines test_baselines.cpp)
  target_link_libraries(test_baselines PRIVATE stride::bus stride::test_support GTest::gtest
                                               GTest::gtest_main)
  target_compile_definitions(test_baselines PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                                    STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(test_baselines stride-plant stride-wmg stride-hlip stride-wbc)
  foreach(case IN ITEMS WmgWalksThePapersSpeedForTwentySeconds
                        HlipWalksThePapersSpeedForTwentySeconds BothFallUnderThePapersPushWhileStepping)
    add_test(NAME baselines.${case} COMMAND test_baselines --gtest_filter=Baselines.${case})
    stride_label_test(baselines.${case} integration planners)
    set_tests_properties(baselines.${case} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# Walking on perception (issue #12): plant, MPC, controller and perception as processes
if(TARGET stride-perception)
  add_executable(test_terrain_walking test_terrain_walking.cpp)
  target_link_libraries(test_terrain_walking PRIVATE stride::bus stride::test_support GTest::gtest
                                                     GTest::gtest_main)
  target_compile_definitions(test_terrain_walking PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                                          STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(test_terrain_walking stride-plant stride-mpc stride-wbc stride-perception)
  foreach(case IN ITEMS ThePapersWaveFieldOnPerception AFrozenPerceptionFallsBackAndTheWalkGoesOn
                       TwoLockstepRunsOnPerceptionAreByteIdentical)
    add_test(NAME terrain_walking.${case}
             COMMAND test_terrain_walking --gtest_filter=TerrainWalking.${case})
    stride_label_test(terrain_walking.${case} integration perception)
    set_tests_properties(terrain_walking.${case} PROPERTIES TIMEOUT 600)
  endforeach()
endif()

# The walking stack across hosts (issue #14 §1) and the secure walk (issue #17): the MPC on another
# emulated host (deploy/launch.sh --place), mixed vendors, lockstep; domains 144-146 (kRemote)
add_executable(test_remote_walking test_remote_walking.cpp)
target_link_libraries(test_remote_walking PRIVATE stride::bus stride::test_support GTest::gtest
                                                  GTest::gtest_main)
target_compile_definitions(test_remote_walking PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                                       STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_remote_walking stride-plant stride-mpc stride-wbc stride-security-policy)
foreach(case IN ITEMS TheMpcOnAnotherHostMixedVendorsWalksAsOnOneHost
                      LockstepAcrossHostsIsByteIdenticalToOneHost
                      TheSecureWalkWithTheMpcOnAnotherHost)
  add_test(NAME remote_walking.${case} COMMAND test_remote_walking --gtest_filter=RemoteWalking.${case})
  set_tests_properties(remote_walking.${case} PROPERTIES TIMEOUT 300)
endforeach()
stride_label_test(remote_walking.TheMpcOnAnotherHostMixedVendorsWalksAsOnOneHost integration mpc)
stride_label_test(remote_walking.LockstepAcrossHostsIsByteIdenticalToOneHost integration mpc)
stride_label_test(remote_walking.TheSecureWalkWithTheMpcOnAnotherHost integration security)
