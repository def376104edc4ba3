# common/bus: stride::bus, one publish/subscribe API over Fast DDS, Cyclone DDS and in-process.
add_library(stride_bus STATIC
  src/common.cpp
  src/participant.cpp
  src/inproc_backend.cpp
  src/fastdds_backend.cpp
  src/cyclone_backend.cpp)
add_library(stride::bus ALIAS stride_bus)
target_include_directories(stride_bus PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(stride_bus PUBLIC stride::msg Threads::Threads
                                 PRIVATE stride_idl_fastdds stride_idl_cyclone)
# Default transport profiles (loopback only), found relative to the source tree unless
# $STRIDE_PROFILE_DIR says otherwise.
target_compile_definitions(stride_bus PRIVATE
  STRIDE_DEFAULT_PROFILE_DIR="${STRIDE_SOURCE_DIR}/deploy/profiles")

add_subdirectory(tools)
