# common/bus: stride::bus, one publish/subscribe API over Fast DDS, Cyclone DDS and in-process.
add_library(stride_bus STATIC
  src/common.cpp
  src/participant.cpp
  src/inproc_backend.cpp
  src/fastdds_backend.cpp
  src/cyclone_backend.cpp
  src/security.cpp)
add_library(stride::bus ALIAS stride_bus)
target_include_directories(stride_bus PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(stride_bus PUBLIC stride::msg Threads::Threads
                                 PRIVATE stride_idl_fastdds stride_idl_cyclone OpenSSL::Crypto)
# DDS Security: the identity files are checked with OpenSSL's libcrypto (what both vendors' plugins
# use), and Cyclone's builtin plugins are loaded by full path (Debian puts them in a private folder).
find_package(OpenSSL REQUIRED)
get_target_property(stride_ddsc_location CycloneDDS::ddsc LOCATION)
get_filename_component(stride_ddsc_dir "${stride_ddsc_location}" DIRECTORY)
find_path(STRIDE_CYCLONE_SECURITY_DIR libdds_security_auth.so
          HINTS ${stride_ddsc_dir} ${stride_ddsc_dir}/libddsc0debian
          PATH_SUFFIXES libddsc0debian)
if(NOT STRIDE_CYCLONE_SECURITY_DIR)
  message(FATAL_ERROR "Cyclone DDS security plugins (libdds_security_auth.so) not found near "
                      "${stride_ddsc_location}; Debian's libddsc0debian package ships them")
endif()
target_compile_definitions(stride_bus PRIVATE
  STRIDE_CYCLONE_SECURITY_DIR="${STRIDE_CYCLONE_SECURITY_DIR}")

# Default transport profiles (loopback only), found relative to the source tree unless
# $STRIDE_PROFILE_DIR says otherwise.
target_compile_definitions(stride_bus PRIVATE
  STRIDE_DEFAULT_PROFILE_DIR="${STRIDE_SOURCE_DIR}/deploy/profiles")

# The link-fault layer (faults.hpp) and its configuration (fault_config.hpp, YAML): a library of
# its own, so that the bus itself does not depend on a YAML reader.
add_library(stride_bus_faults STATIC src/faults.cpp src/fault_config.cpp)
add_library(stride::bus_faults ALIAS stride_bus_faults)
target_link_libraries(stride_bus_faults PUBLIC stride::bus PRIVATE yaml-cpp)

add_subdirectory(tools)
