# stride::bus and the generated stride::msg code. The DDS tests use real UDP loopback sockets, on a
# domain id derived from the process id so that parallel ctest runs do not cross-talk.
stride_add_test(NAME test_bus_messages SOURCES test_messages.cpp
                LIBS stride::msg stride_idl_fastdds stride_idl_cyclone nlohmann_json::nlohmann_json
                KIND unit AREA bus TIMEOUT 60)
stride_add_test(NAME test_bus SOURCES test_bus.cpp LIBS stride::bus stride::test_support KIND unit AREA bus TIMEOUT 180)
stride_add_test(NAME test_bus_bad_input SOURCES test_bad_input.cpp
                LIBS stride::bus stride_idl_cyclone KIND unit AREA bus TIMEOUT 120)
stride_add_test(NAME test_bus_no_alloc SOURCES test_no_alloc.cpp LIBS stride::bus stride::test_support
                Eigen3::Eigen
                KIND unit AREA bus TIMEOUT 60)
stride_add_test(NAME test_bus_local_deadline SOURCES test_local_deadline.cpp LIBS stride::bus stride::test_support
                KIND unit AREA bus TIMEOUT 60)
add_test(NAME test_stride_topic
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_stride_topic.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
stride_label_test(test_stride_topic unit bus)
set_tests_properties(test_stride_topic PROPERTIES TIMEOUT 60)
# Debian's libfastrtps 2.9 deletes an RTPSWriter member with a mismatched size inside the library
# (RTPSWriter::~RTPSWriter); that is not stride's to fix, so ASan's check for it is off here.
if(STRIDE_SANITIZE)
  set_tests_properties(test_bus test_bus_bad_input test_bus_no_alloc test_stride_topic PROPERTIES
                       ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0")
endif()
# the message generator itself: forbidden IDL is refused with file:line and the reason
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME test_gen_messages
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_gen_messages.py
                 ${STRIDE_SOURCE_DIR}/idl/gen_messages.py ${STRIDE_SOURCE_DIR}/idl/stride.idl)
stride_label_test(test_gen_messages unit bus)
# the link-fault layer: models, determinism, queue, wrappers (inproc), parser; then on real DDS
# across vendors (domains kBusFaults 130, 131).
stride_add_test(NAME test_bus_faults SOURCES test_faults.cpp LIBS stride::bus_faults
                KIND unit AREA bus TIMEOUT 60)
stride_add_test(NAME test_bus_faults_dds SOURCES test_faults_dds.cpp LIBS stride::bus_faults stride::test_support
                KIND unit AREA bus TIMEOUT 120)
# sequence and sim-time checks for the services' nodes (freshness.hpp, issue #16)
stride_add_test(NAME test_bus_freshness SOURCES test_freshness.cpp LIBS stride::bus KIND unit AREA bus TIMEOUT 30)
