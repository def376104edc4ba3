# tests/fuzz: libFuzzer targets of every loader and decoder that takes outside input (issue #16 §3,
# docs/reliability.md). Each target is one LLVMFuzzerTestOneInput in fuzz_<name>.cpp, built twice:
#
#   fuzz_replay_<name>   every build (gcc too): replays the seed corpus (corpus/<name>) and the
#                        regression inputs fuzzing found (regressions/<name>): ctest
#                        fuzz_replay.<name>, kind fuzz, in the normal suite
#   fuzz_<name>          with -DSTRIDE_FUZZ=ON (clang, sanitizers): the libFuzzer binary; ctest
#                        fuzz.<name> runs it for STRIDE_FUZZ_SECONDS (deploy/ci/sanitizers.sh)

set(STRIDE_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz.<name> ctest test fuzzes")

add_executable(fuzz_cdr_seeds cdr_seeds.cpp)
target_link_libraries(fuzz_cdr_seeds PRIVATE stride_idl_fastdds)

function(stride_fuzz_target name)
  cmake_parse_arguments(F "" "AREA;CORPUS" "LIBS;INCLUDES" ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_CORPUS})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${F_LIBS})
  target_include_directories(fuzz_replay_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${F_INCLUDES})
  add_test(NAME fuzz_replay.${name} COMMAND fuzz_replay_${name} ${corpus} ${regressions})
  stride_label_test(fuzz_replay.${name} fuzz ${F_AREA})
  set_tests_properties(fuzz_replay.${name} PROPERTIES TIMEOUT 120)
  if(STRIDE_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${F_INCLUDES})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${name}> ${name}
                     ${corpus} ${regressions} ${STRIDE_FUZZ_SECONDS})
    stride_label_test(fuzz.${name} fuzz ${F_AREA})
    math(EXPR limit "${STRIDE_FUZZ_SECONDS} * 3 + 60")
    set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT ${limit})
  endif()
endfunction()

stride_fuzz_target(urdf AREA model CORPUS urdf LIBS stride::model)
stride_fuzz_target(scenario AREA plant CORPUS scenario LIBS stride::plant)
stride_fuzz_target(mpc_settings AREA mpc CORPUS mpc_settings LIBS stride::mpc)
stride_fuzz_target(tsc_settings AREA wbc CORPUS tsc_settings LIBS stride::wbc)
stride_fuzz_target(qp_problem AREA qp CORPUS qp_problem LIBS stride::qp)
stride_fuzz_target(topic_options AREA bus CORPUS topic_options
                   INCLUDES ${STRIDE_SOURCE_DIR}/common/bus/tools)
stride_fuzz_target(cdr_fastdds AREA bus CORPUS cdr LIBS stride_idl_fastdds
                   INCLUDES ${STRIDE_SOURCE_DIR}/common/bus/src)
stride_fuzz_target(cdr_cyclone AREA bus CORPUS cdr LIBS stride_idl_cyclone)
