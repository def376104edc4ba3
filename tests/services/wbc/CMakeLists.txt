if(NOT TARGET stride::wbc)
  return()
endif()
stride_add_test(NAME test_wbc_settings SOURCES test_settings.cpp LIBS stride::wbc stride::test_support KIND unit AREA wbc)
stride_add_test(NAME test_wbc_contact_wrench_cone SOURCES test_contact_wrench_cone.cpp
                LIBS stride::wbc stride::test_support KIND unit AREA wbc)
stride_add_test(NAME test_wbc_swing_and_plan SOURCES test_swing_and_plan.cpp LIBS stride::wbc stride::test_support
                KIND unit AREA wbc)
stride_add_test(NAME test_wbc_tsc SOURCES test_tsc.cpp LIBS stride::wbc stride::test_support KIND unit AREA wbc)
# a separate binary: it interposes malloc to prove the tick does not allocate
stride_add_test(NAME test_wbc_no_allocation SOURCES test_no_allocation.cpp
                LIBS stride::wbc stride::test_support
                KIND unit AREA wbc)
stride_add_test(NAME test_wbc_node SOURCES test_node.cpp LIBS stride::wbc stride::test_support KIND unit AREA wbc)
# the friction and normal-force limits of mpc.yaml, tsc.yaml and the scenarios nest
if(TARGET stride::mpc AND TARGET stride::plant)
  stride_add_test(NAME test_wbc_limits_agree SOURCES test_limits_agree.cpp
                  LIBS stride::wbc stride::mpc stride::plant KIND unit AREA wbc TIMEOUT 60)
endif()
# closed loop over the in-process bus: the real plant service and the real wbc loop in one process
if(TARGET stride::wbc_app AND TARGET stride::plant_io)
  stride_add_test(NAME test_wbc_closed_loop_inproc SOURCES test_closed_loop_inproc.cpp
                  LIBS stride::wbc_app stride::test_support stride::plant_io nlohmann_json::nlohmann_json
                  KIND integration AREA wbc TIMEOUT 600)
endif()
# interface contract of the running stride-wbc binary over both DDS vendors
if(TARGET stride::contract AND TARGET stride-wbc)
  stride_add_test(NAME test_wbc_contract SOURCES test_wbc_contract.cpp LIBS stride::contract
                  stride::test_support stride::model stride_idl_cyclone KIND conformance AREA wbc
                  TIMEOUT 120)
  add_dependencies(test_wbc_contract stride-wbc)
endif()
# docs/wbc.md: bad settings or vendor give one line naming the file, key and value, and exit 2;
# the wrapper prints the exit code after the output, so a crash or a run (--duration bounds it)
# does not match
if(TARGET stride-wbc)
  add_test(NAME test_wbc_bad_settings
           COMMAND sh -c "sed 's/^K_P_q: 20 /K_P_q: stiff/' \"$2\" > \"$1\" && \"$0\" --dds inproc --config \"$1\" --duration 2 2>&1; echo \"exit code $?\""
                   $<TARGET_FILE:stride-wbc> ${CMAKE_CURRENT_BINARY_DIR}/bad_tsc.yaml
                   ${STRIDE_SOURCE_DIR}/deploy/config/tsc.yaml)
  set_tests_properties(test_wbc_bad_settings PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
                       "stride-wbc: [^\n]*bad_tsc.yaml[^\n]*K_P_q[^\n]*stiff[^\n]*\nexit code 2\n")
  stride_label_test(test_wbc_bad_settings unit wbc)
  add_test(NAME test_wbc_bad_vendor
           COMMAND sh -c "\"$0\" --dds rti --duration 2 2>&1; echo \"exit code $?\""
                   $<TARGET_FILE:stride-wbc>)
  set_tests_properties(test_wbc_bad_vendor PROPERTIES TIMEOUT 30 PASS_REGULAR_EXPRESSION
                       "stride-wbc: [^\n]*'rti'[^\n]*\nexit code 2\n")
  stride_label_test(test_wbc_bad_vendor unit wbc)
endif()
# plant and wbc as separate processes over DDS through deploy/launch.sh (lockstep, 3 s of sim)
if(TARGET stride-wbc AND TARGET stride-plant)
  stride_add_test(NAME test_wbc_plant_dds SOURCES test_wbc_plant_dds.cpp
                  LIBS stride::bus stride::test_support nlohmann_json::nlohmann_json KIND integration AREA wbc
                  TIMEOUT 180)
  add_dependencies(test_wbc_plant_dds stride-wbc stride-plant)
  # the same processes, four runs of 2 s: logs byte-identical on repeat and across vendors
  stride_add_test(NAME test_wbc_lockstep_determinism SOURCES test_wbc_lockstep_determinism.cpp
                  LIBS stride::bus stride::test_support nlohmann_json::nlohmann_json KIND integration AREA wbc
                  TIMEOUT 240)
  add_dependencies(test_wbc_lockstep_determinism stride-wbc stride-plant)
endif()
# plans lost mid-walk and back: plant, MPC and controller nodes in one process, lockstep, no bus
if(TARGET stride::mpc_node AND TARGET stride::plant)
  stride_add_test(NAME test_wbc_plan_loss SOURCES test_plan_loss.cpp
                  LIBS stride::wbc stride::test_support stride::mpc_node stride::plant nlohmann_json::nlohmann_json
                  KIND integration AREA wbc TIMEOUT 240)
endif()
