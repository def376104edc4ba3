# idl/: the message contract and everything generated from it at build time.
#   stride_msg (stride::msg)      plain C++ types, equality, finite-check, JSON (idl/gen_messages.py)
#   stride_idl_fastdds            fastddsgen classes + conversions (used only by common/bus)
#   stride_idl_cyclone            idlc C types + conversions (used only by common/bus)
set(STRIDE_IDL ${CMAKE_CURRENT_SOURCE_DIR}/stride.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
# the generator needs only the standard library; prefer the system interpreter over a pyenv shim
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(gen_outputs
  ${gen_dir}/include/stride/msg/messages.hpp
  ${gen_dir}/src/messages.cpp
  ${gen_dir}/include/stride/msg/fastdds_convert.hpp
  ${gen_dir}/include/stride/msg/cyclone_convert.hpp
  ${gen_dir}/include/stride/msg/test_pattern.hpp)
add_custom_command(
  OUTPUT ${gen_outputs}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_messages.py ${STRIDE_IDL} ${gen_dir}
  DEPENDS ${STRIDE_IDL} ${CMAKE_CURRENT_SOURCE_DIR}/gen_messages.py
  COMMENT "Generating stride::msg types from stride.idl"
  VERBATIM)
add_custom_target(stride_msg_generate DEPENDS ${gen_outputs})

add_library(stride_msg STATIC ${gen_dir}/src/messages.cpp)
add_library(stride::msg ALIAS stride_msg)
add_dependencies(stride_msg stride_msg_generate)
target_include_directories(stride_msg PUBLIC $<BUILD_INTERFACE:${gen_dir}/include>)
target_compile_features(stride_msg PUBLIC cxx_std_20)

# Fast DDS types (no -typeobject: type objects break interop with Cyclone 0.10).
set(fast_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(fast_outputs ${fast_dir}/stride.cxx ${fast_dir}/stride.h ${fast_dir}/stridePubSubTypes.cxx
                 ${fast_dir}/stridePubSubTypes.h)
find_program(FASTDDSGEN fastddsgen REQUIRED)
add_custom_command(
  OUTPUT ${fast_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${fast_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${fast_dir} ${STRIDE_IDL}
  DEPENDS ${STRIDE_IDL}
  COMMENT "fastddsgen stride.idl"
  VERBATIM)
add_library(stride_idl_fastdds STATIC ${fast_dir}/stride.cxx ${fast_dir}/stridePubSubTypes.cxx)
target_include_directories(stride_idl_fastdds PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(stride_idl_fastdds PUBLIC stride_msg fastrtps fastcdr)
target_compile_options(stride_idl_fastdds PRIVATE -w)  # vendor-generated code

# Cyclone DDS C types through the CycloneDDS CMake package. idlc writes stride.{c,h} next to
# fastdds/, so both vendors' headers are reached from one include folder without ambiguity.
idlc_generate(TARGET stride_idl_cyclone_gen FILES ${STRIDE_IDL})
add_library(stride_idl_cyclone STATIC)
target_link_libraries(stride_idl_cyclone PRIVATE stride_idl_cyclone_gen)
target_link_libraries(stride_idl_cyclone PUBLIC stride_msg CycloneDDS::ddsc)
target_include_directories(stride_idl_cyclone PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(stride_idl_cyclone PRIVATE -w)
