add_executable(stride-topic stride_topic.cpp)
target_link_libraries(stride-topic PRIVATE stride::bus)
add_executable(stride-link-faults stride_link_faults.cpp)
target_link_libraries(stride-link-faults PRIVATE stride::bus_faults)

add_executable(stride-security-policy stride_security_policy.cpp)
target_link_libraries(stride-security-policy PRIVATE stride::bus OpenSSL::Crypto)
