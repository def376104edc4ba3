# tests/conformance: the bus conformance suite (modelled on the OMG DDS-RTPS interoperability
# tests) and the per-service interface-contract harness. See docs/conformance.md.
#
#   stride_conformance       the cases (pub and sub side of each) and the IDL-generated fillers
#   stride-conformance-app   one side of one case in one process: --dds --role --case --domain
#   conformance.<case>.<pub>_to_<sub>   ctest: the two sides as two processes, every vendor pair
#   test_conformance_inproc  ctest: every case on the in-process backend, both sides in one process
#   stride_contract          the interface-contract harness library (stride::contract)
#
# Domain ids: this folder owns 10..99 of the allocation in common/bus/include/stride/bus/
# test_domains.hpp (table in docs/bus.md): 10..69 for the pair cases below, two per test, 90/91
# test_contract_demo, 98 test_netns_interop; so that ctest -j never runs two tests on one domain.

if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(fill_hpp ${CMAKE_CURRENT_BINARY_DIR}/gen/include/stride/conformance/fill.hpp)
add_custom_command(
  OUTPUT ${fill_hpp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/gen/include/stride/conformance
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_fill.py ${STRIDE_SOURCE_DIR}/idl/stride.idl ${fill_hpp}
  DEPENDS ${STRIDE_SOURCE_DIR}/idl/stride.idl ${CMAKE_CURRENT_SOURCE_DIR}/gen_fill.py
  COMMENT "Generating the conformance fillers from stride.idl"
  VERBATIM)
add_custom_target(stride_conformance_generate DEPENDS ${fill_hpp})

add_library(stride_conformance STATIC src/cases.cpp src/fill_check.cpp)
add_dependencies(stride_conformance stride_conformance_generate)
target_include_directories(stride_conformance PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/gen/include)
target_link_libraries(stride_conformance PUBLIC stride::bus PRIVATE nlohmann_json::nlohmann_json
                                                      stride::test_support)

add_executable(stride-conformance-app src/conformance_app.cpp)
target_link_libraries(stride-conformance-app PRIVATE stride_conformance)

# Every case x {fast, cyclone} x {fast, cyclone}, as two processes. Keep in step with allCases()
# (test_conformance_inproc fails when a case is missing here).
set(conformance_cases fields deadline_compatible deadline_incompatible deadline_missed late_joiner
                      domains unmatch)
set(conformance_domain 10)
foreach(case_name IN LISTS conformance_cases)
  foreach(pub_vendor fast cyclone)
    foreach(sub_vendor fast cyclone)
      set(test_name conformance.${case_name}.${pub_vendor}_to_${sub_vendor})
      add_test(NAME ${test_name}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.sh $<TARGET_FILE:stride-conformance-app>
                       ${case_name} ${pub_vendor} ${sub_vendor} ${conformance_domain} 25)
      stride_label_test(${test_name} conformance bus)
      set_tests_properties(${test_name} PROPERTIES TIMEOUT 40)
      math(EXPR conformance_domain "${conformance_domain} + 2")
    endforeach()
  endforeach()
endforeach()

if(conformance_domain GREATER 68)
  message(FATAL_ERROR "tests/conformance: the pair cases need domains up to ${conformance_domain}, "
                      "beyond 10..69 (see stride/bus/test_domains.hpp)")
endif()

# The same cases with shared memory on, and the no-loss check (tests/conformance/shm).
add_subdirectory(shm)

# Self-test: a publisher that corrupts one field must make the pair fail, naming the field.
add_test(NAME conformance.fields.detects_corruption
         COMMAND ${CMAKE_COMMAND} -E env STRIDE_CONFORMANCE_CORRUPT=1
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/run_pair.sh $<TARGET_FILE:stride-conformance-app>
                 fields fast cyclone ${conformance_domain} 12)
stride_label_test(conformance.fields.detects_corruption conformance bus)
set_tests_properties(conformance.fields.detects_corruption PROPERTIES TIMEOUT 30
  PASS_REGULAR_EXPRESSION "FAIL fields sub .*differs at header.sim_time_ns: expected")
math(EXPR conformance_domain "${conformance_domain} + 2")

stride_add_test(NAME test_conformance_inproc SOURCES test_conformance_inproc.cpp
                LIBS stride_conformance KIND conformance AREA bus TIMEOUT 120)
string(REPLACE ";" "," conformance_cases_csv "${conformance_cases}")
target_compile_definitions(test_conformance_inproc PRIVATE
  STRIDE_CONFORMANCE_CASES="${conformance_cases_csv}")

# The bus demo services that deploy/run.sh launches until the plant and controllers are ready
# (build/bin/stride-demo-talker, stride-demo-listener).
add_executable(stride-demo-talker demo/demo_talker.cpp)
target_link_libraries(stride-demo-talker PRIVATE stride::bus)
add_executable(stride-demo-listener demo/demo_listener.cpp)
target_link_libraries(stride-demo-listener PRIVATE stride::bus)

# deploy/launch.sh with stand-in services: errors, supervision, clean stop.
add_test(NAME test_launch_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_launch.sh)
stride_label_test(test_launch_script integration bus)
set_tests_properties(test_launch_script PROPERTIES TIMEOUT 60)

# deploy/launch.sh restart policies (deploy/lib/supervise.sh) and --faults, with stand-in services.
add_test(NAME test_launch_restart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_launch_restart.sh $<TARGET_FILE_DIR:stride-link-faults>)
stride_label_test(test_launch_restart integration bus)
set_tests_properties(test_launch_restart PROPERTIES TIMEOUT 60)

# deploy/launch.sh crash reports (launch.log, launch_summary.json): exit statuses and signals,
# with and without a restart policy, with stand-in services (issue #16 §1)
add_test(NAME test_launch_crashes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_launch_crashes.sh)
stride_label_test(test_launch_crashes integration bus)
set_tests_properties(test_launch_crashes PROPERTIES TIMEOUT 300)

# deploy/tolerance_curve.py against a stand-in launcher with a known tolerance (no DDS).
add_test(NAME test_tolerance_curve COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_tolerance_curve.sh)
stride_label_test(test_tolerance_curve unit bus)
set_tests_properties(test_tolerance_curve PROPERTIES TIMEOUT 60)

# With the real services (domains kRemote 140, 141): the whole-body controller killed with SIGKILL
# under a standing plant is restarted and the run finishes upright; and the standing stack with the
# MPC on another emulated host (network namespaces; skipped, exit 77, where they cannot be made).
if(TARGET stride-plant AND TARGET stride-wbc AND TARGET stride-mpc)
  add_test(NAME test_restart_stack
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_restart_stack.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} 140)
  stride_label_test(test_restart_stack integration bus)
  set_tests_properties(test_restart_stack PROPERTIES TIMEOUT 120)
  add_test(NAME test_hosts_stack
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hosts_stack.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} 141)
  stride_label_test(test_hosts_stack integration bus)
  set_tests_properties(test_hosts_stack PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77)
  # docs/deploy.md's two-machine recipe (--peers) behind its nftables rules (domain 142)
  add_test(NAME test_peers_firewall
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_peers_firewall.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} 142)
  stride_label_test(test_peers_firewall integration bus)
  set_tests_properties(test_peers_firewall PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77)
endif()

# A RobotState stream across two network namespaces, each with another vendor, both directions;
# skipped (exit 77) where namespaces cannot be created.
add_test(NAME test_netns_interop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_interop.sh $<TARGET_FILE_DIR:stride-demo-talker> 98)
stride_label_test(test_netns_interop integration bus)
set_tests_properties(test_netns_interop PROPERTIES TIMEOUT 90 SKIP_RETURN_CODE 77)

# The interface-contract harness: declarations + checks of a running service (stride::contract).
add_library(stride_contract STATIC src/contract.cpp)
add_library(stride::contract ALIAS stride_contract)
target_include_directories(stride_contract PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_contract PUBLIC stride::bus)

stride_add_test(NAME test_contract SOURCES test_contract.cpp LIBS stride::contract
                KIND unit AREA bus TIMEOUT 60)
stride_add_test(NAME test_contract_demo SOURCES test_contract_demo.cpp LIBS stride::contract
                KIND conformance AREA bus TIMEOUT 60)
add_dependencies(test_contract_demo stride-demo-talker)

# The suite's own checks (comparison, completeness of the fill patterns) can fail.
stride_add_test(NAME test_conformance_fill SOURCES test_fill.cpp LIBS stride_conformance
                KIND unit AREA bus TIMEOUT 30)
