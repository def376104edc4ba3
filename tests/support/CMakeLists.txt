# stride::test_support: helpers shared by the closed-loop and integration tests (header-only).
add_library(stride_test_support INTERFACE)
add_library(stride::test_support ALIAS stride_test_support)
target_include_directories(stride_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stride_test_support INTERFACE GTest::gtest nlohmann_json::nlohmann_json)
