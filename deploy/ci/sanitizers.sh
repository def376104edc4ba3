#!/usr/bin/env bash
# The sanitizer and fuzzing job of CI (issue #16 §3-§4, docs/reliability.md): one clang build with
# AddressSanitizer + UndefinedBehaviorSanitizer (+ libFuzzer's coverage instrumentation) serves both
#   - a named subset of the unit tests and one closed-loop integration test, under the sanitizers;
#   - every libFuzzer target of tests/fuzz, STRIDE_FUZZ_SECONDS (default 20) each, and the replay
#     of their seed corpora and committed regression inputs.
# Called by deploy/test.sh when STRIDE_SANITIZERS=1 (off by default until measured on a clean clone). Build folder: $STRIDE_SAN_BUILD_DIR
# (default build-sanitize). Prints the time of each phase.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${STRIDE_SAN_BUILD_DIR:-$root/build-sanitize}"
seconds="${STRIDE_FUZZ_SECONDS:-20}"
jobs="${STRIDE_BUILD_JOBS:-2}"

# The unit tests run under the sanitizers: every loader, the numerics of model, qp, plant and wbc,
# and the message layer. Left out to fit the CI budget (about 14 min for this script): the rest of
# the unit tests (they repeat these paths at more cost: the mpc formulation, the no-allocation
# tests, whose counting allocator ASan replaces) and every DDS test but the bad-input one.
unit_tests=(
  test_math_rotation test_model_loading test_model_kinematics test_model_dynamics
  test_qp_solver test_qp_files test_qp_active_set
  test_plant_scenario test_plant_physics
  test_wbc_settings test_wbc_tsc
  test_bus_messages test_bus_bad_input
)
# The closed loop: the whole-body controller standing the ODE humanoid over the in-process bus.
closed_loop_test=test_wbc_closed_loop_inproc
closed_loop_filter="WbcClosedLoopInproc.StandsInLockstep"
fuzz_names=(urdf scenario mpc_settings tsc_settings qp_problem topic_options cdr_fastdds cdr_cyclone)

phase_start=$SECONDS
phase() { echo "sanitizers: $1 ($((SECONDS - phase_start)) s so far)"; }

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_C_FLAGS_SANITIZE="-O1 -gline-tables-only" \
  -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only" \
  -DSTRIDE_SANITIZE=ON -DSTRIDE_FUZZ=ON -DSTRIDE_BUILD_BENCHMARKS=OFF \
  -DSTRIDE_FUZZ_SECONDS="$seconds" "${launcher[@]}" >/dev/null
phase "configured"

targets=("${unit_tests[@]}" "$closed_loop_test")
for name in "${fuzz_names[@]}"; do targets+=("fuzz_$name" "fuzz_replay_$name"); done
cmake --build "$build" -j "$jobs" --target "${targets[@]}" >"$build/sanitizers-build.log" 2>&1 || {
  tail -n 40 "$build/sanitizers-build.log"
  echo "sanitizers: build failed (log: $build/sanitizers-build.log)"
  exit 1
}
phase "built ${#targets[@]} targets"

export ASAN_OPTIONS="${ASAN_OPTIONS:-new_delete_type_mismatch=0:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
regex="^($(IFS='|'; echo "${unit_tests[*]}"))\$"
(cd "$build" && ctest --output-on-failure -j "$jobs" -R "$regex") || status=1
phase "unit tests under ASan+UBSan"
(cd "$build" && GTEST_FILTER="$closed_loop_filter" ctest --output-on-failure -R "^${closed_loop_test}\$") ||
  status=1
phase "closed loop ($closed_loop_filter) under ASan+UBSan"
(cd "$build" && ctest --output-on-failure -j "$jobs" -L fuzz) || status=1
phase "fuzzing, ${seconds} s per target, and the replays"
exit "$status"
