# Shared CMake helpers for stride.

# Adds each listed folder that has a CMakeLists.txt. With -DSTRIDE_ONLY=<regex> (a developer's
# partial build) only folders whose path below the source root matches are added; container folders
# (tests, bench) are always entered.
set(STRIDE_ONLY "" CACHE STRING "Regex of component folders to build (empty: all)")
function(stride_add_subdirectories)
  foreach(dir IN LISTS ARGN)
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      continue()
    endif()
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
    if(STRIDE_ONLY AND NOT dir STREQUAL "bench" AND NOT rel MATCHES "${STRIDE_ONLY}")
      continue()
    endif()
    add_subdirectory(${dir})
  endforeach()
endfunction()

# stride_add_test(NAME name SOURCES a.cpp ... LIBS lib ... KIND unit|conformance|integration|fuzz
#                 AREA bus|model|qp|plant|wbc|mpc|perception|planners|viewer|security [TIMEOUT s])
# Builds a gtest binary, registers it with ctest as a single test, and labels it with its kind and
# area so that `ctest -L conformance` or `ctest -L mpc` selects it.
function(stride_add_test)
  cmake_parse_arguments(T "" "NAME;KIND;AREA;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  stride_check_labels(${T_NAME} "${T_KIND}" "${T_AREA}")
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}"
                                               STRIDE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_KIND};${T_AREA}" TIMEOUT ${T_TIMEOUT})
  stride_sanitizer_environment(${T_NAME})
endfunction()

# Debian's libfastrtps 2.9 frees an RTPSWriter with a mismatched sized delete inside the library;
# ASan would abort every test that touches Fast DDS on it, so that one check is off in sanitizer runs.
function(stride_sanitizer_environment name)
  if(STRIDE_SANITIZE)
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0")
  endif()
endfunction()

# The kind and area labels every ctest test carries (DEVELOPERS.md: "Labels").
set(STRIDE_TEST_KINDS "unit|conformance|integration|fuzz")
set(STRIDE_TEST_AREAS "bus|model|qp|plant|wbc|mpc|perception|planners|viewer|security")
function(stride_check_labels name kind area)
  if(NOT kind MATCHES "^(${STRIDE_TEST_KINDS})$")
    message(FATAL_ERROR "test ${name}: KIND must be one of ${STRIDE_TEST_KINDS}, got '${kind}'")
  endif()
  if(NOT area MATCHES "^(${STRIDE_TEST_AREAS})$")
    message(FATAL_ERROR "test ${name}: AREA must be one of ${STRIDE_TEST_AREAS}, got '${area}'")
  endif()
endfunction()

# stride_label_test(name KIND AREA) labels a test added by hand with add_test().
function(stride_label_test name kind area)
  stride_check_labels(${name} "${kind}" "${area}")
  set_tests_properties(${name} PROPERTIES LABELS "${kind};${area}")
  stride_sanitizer_environment(${name})
endfunction()

# stride_add_benchmark(NAME name SOURCES ... LIBS ...) builds a Google Benchmark binary in bin/.
function(stride_add_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT STRIDE_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${B_NAME} PRIVATE STRIDE_SOURCE_DIR="${STRIDE_SOURCE_DIR}")
endfunction()
