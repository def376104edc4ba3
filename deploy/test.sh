#!/usr/bin/env bash
# Installs what is missing, builds stride, and runs every ctest test (unit, conformance, integration).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRIDE_BUILD_DIR:-$root/build}"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
cd "$build"
ctest --output-on-failure -j "${STRIDE_TEST_JOBS:-2}" "$@"
# the sanitizer and fuzzing job (deploy/ci/sanitizers.sh, docs/reliability.md): on the whole run
# (no ctest arguments) when STRIDE_SANITIZERS=1; off by default until its CI time is measured on a
# clean clone (issue #16)
if [[ $# -eq 0 && "${STRIDE_SANITIZERS:-0}" == 1 ]]; then
  "$root/deploy/ci/sanitizers.sh"
fi
