add_executable(stride-topic stride_topic.cpp)
target_link_libraries(stride-topic PRIVATE stride::bus)
