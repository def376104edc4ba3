#!/usr/bin/env bash
# Installs what is missing, builds stride, and runs every ctest test (unit, conformance, integration).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRIDE_BUILD_DIR:-$root/build}"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
cd "$build"
ctest --output-on-failure -j "${STRIDE_TEST_JOBS:-2}" "$@"
# the whole run (no ctest arguments, as CI does) adds the sanitizer and fuzzing job
if [[ $# -eq 0 && "${STRIDE_SKIP_SANITIZERS:-0}" != 1 ]]; then
  "$root/deploy/ci/sanitizers.sh"
fi
