# tests/security: DDS Security on both vendors (docs/security.md). Domains 80-89 (kSecurity in
# stride/bus/test_domains.hpp): 80 bad identities, 81 the secure stack's vendor pairs, 82/83 hostile
# participants (secure stack / open control), 84 the wire capture.
add_executable(stride-security-probe security_probe.cpp)
target_link_libraries(stride-security-probe PRIVATE stride::bus)

stride_add_test(NAME test_security_policy SOURCES test_security_policy.cpp
                LIBS stride::bus stride::mpc KIND unit AREA security TIMEOUT 30)

# a 77 exit is a skip (the wire test without root, namespaces or tcpdump), with the reason printed
add_test(NAME test_security_setup
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_security_setup.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${STRIDE_SOURCE_DIR})
stride_label_test(test_security_setup conformance security)
add_test(NAME test_security_stack
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_security_stack.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${STRIDE_SOURCE_DIR})
stride_label_test(test_security_stack integration security)
add_test(NAME test_security_rogue
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_security_rogue.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${STRIDE_SOURCE_DIR})
stride_label_test(test_security_rogue integration security)
add_test(NAME test_security_wire
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_security_wire.sh
                 ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${STRIDE_SOURCE_DIR})
stride_label_test(test_security_wire integration security)
set_tests_properties(test_security_setup test_security_stack test_security_rogue test_security_wire
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
