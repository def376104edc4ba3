#!/usr/bin/env bash
# Configures and builds stride into ${STRIDE_BUILD_DIR:-build}. Extra arguments go to cmake.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRIDE_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${STRIDE_BUILD_TYPE:-Release}" "$@"
cmake --build "$build" -j "${STRIDE_JOBS:-$(nproc)}"
