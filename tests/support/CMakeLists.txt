# stride::test_support: the helpers shared by the tests (header-only, namespace
# stride::test_support), one version of each:
#   files.hpp           readFile
#   run_log.hpp         a plant run's CSV log and JSON summary (readCsv, readJson), launch() of
#                       services through deploy/launch.sh
#   walk_checks.hpp     the walking criteria (expectWalks, expectNoControllerFailures, WalkChecks)
#   wait.hpp            waitUntil (polling, with a deadline)
#   robot.hpp           robotModel(): the real URDF, loaded once; needs stride::model
#   robot_messages.hpp  nominalRobotState(), the joint-PD stand-in as a JointCommand; needs
#                       stride::model and stride::msg
#   plant.hpp           the joint-PD stand-in as a PlantCommand; needs stride::plant
#   malloc_counter.hpp  counts every heap allocation of the process (one source file per binary)
add_library(stride_test_support INTERFACE)
add_library(stride::test_support ALIAS stride_test_support)
target_include_directories(stride_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_test_support INTERFACE GTest::gtest nlohmann_json::nlohmann_json)
