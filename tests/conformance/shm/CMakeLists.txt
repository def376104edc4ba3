# tests/conformance/shm: the bus with shared memory on (#18 §3; docs/conformance.md, "Shared memory").
#   conformance_shm.<case>.<pub>_to_<sub>  every conformance case and vendor pair, both sides with
#                                          deploy/profiles/{fastdds,cyclonedds}_shm.xml
#   shm_no_loss.<pub>_to_<sub>             5000 + 5000 samples at 1 kHz, none lost (stride-shm-stream)
#   shm_roudi_start / shm_roudi_stop       the fixture that runs the iceoryx RouDi for Cyclone
#
# Domains: kBusShm (135..139) of stride/bus/test_domains.hpp: the pair cases share 136 (and 137,
# the `domains` case's N+1), the no-loss pairs 138. They run one at a time (RESOURCE_LOCK
# stride_shm): the RouDi and /dev/shm are machine-wide, and a shared domain must not be used twice.
add_executable(stride-shm-stream shm_stream.cpp)
target_link_libraries(stride-shm-stream PRIVATE stride::bus)

set(shm_profiles
  STRIDE_FASTDDS_PROFILE=${STRIDE_SOURCE_DIR}/deploy/profiles/fastdds_shm.xml
  STRIDE_CYCLONEDDS_PROFILE=${STRIDE_SOURCE_DIR}/deploy/profiles/cyclonedds_shm.xml)
set(shm_state ${CMAKE_CURRENT_BINARY_DIR}/roudi)
set(shm_conformance_domain 136)
set(shm_no_loss_domain 138)

add_test(NAME shm_roudi_start COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/roudi_fixture.sh start ${shm_state})
add_test(NAME shm_roudi_stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/roudi_fixture.sh stop ${shm_state})
foreach(fixture_test shm_roudi_start shm_roudi_stop)
  stride_label_test(${fixture_test} conformance bus)
  set_tests_properties(${fixture_test} PROPERTIES TIMEOUT 30 RESOURCE_LOCK stride_shm)
endforeach()
set_tests_properties(shm_roudi_start PROPERTIES FIXTURES_SETUP stride_roudi)
set_tests_properties(shm_roudi_stop PROPERTIES FIXTURES_CLEANUP stride_roudi)

foreach(case_name IN LISTS conformance_cases)
  foreach(pub_vendor fast cyclone)
    foreach(sub_vendor fast cyclone)
      set(test_name conformance_shm.${case_name}.${pub_vendor}_to_${sub_vendor})
      add_test(NAME ${test_name}
               COMMAND ${CMAKE_COMMAND} -E env ${shm_profiles}
                       bash ${CMAKE_CURRENT_SOURCE_DIR}/../run_pair.sh
                       $<TARGET_FILE:stride-conformance-app> ${case_name} ${pub_vendor}
                       ${sub_vendor} ${shm_conformance_domain} 25)
      stride_label_test(${test_name} conformance bus)
      set_tests_properties(${test_name} PROPERTIES TIMEOUT 40 RESOURCE_LOCK stride_shm
                                                   FIXTURES_REQUIRED stride_roudi)
      # Known defect, shown by ctest as "Not Run (Disabled)": between two Cyclone DDS 0.10.2
      # processes that both have shared memory on, the cases' control notes (reliable,
      # transient-local, keep-last 32) never arrive, and all seven cases time out; with shared
      # memory on one side only they pass. Fast DDS pairs and mixed pairs pass. docs/conformance.md.
      if(pub_vendor STREQUAL "cyclone" AND sub_vendor STREQUAL "cyclone")
        set_tests_properties(${test_name} PROPERTIES DISABLED TRUE)
      endif()
    endforeach()
  endforeach()
endforeach()

foreach(pub_vendor fast cyclone)
  foreach(sub_vendor fast cyclone)
    set(test_name shm_no_loss.${pub_vendor}_to_${sub_vendor})
    add_test(NAME ${test_name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_loss.sh $<TARGET_FILE_DIR:stride-shm-stream>
                     ${shm_no_loss_domain} ${pub_vendor} ${sub_vendor} 5000)
    stride_label_test(${test_name} integration bus)
    set_tests_properties(${test_name} PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77
                                                 RESOURCE_LOCK stride_shm
                                                 FIXTURES_REQUIRED stride_roudi)
  endforeach()
endforeach()

