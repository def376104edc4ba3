#!/usr/bin/env bash
# Installs what is missing, builds stride, and runs every ctest test (unit, conformance, integration).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRIDE_BUILD_DIR:-$root/build}"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
cd "$build"
ctest --output-on-failure -j "${STRIDE_TEST_JOBS:-2}" "$@"
