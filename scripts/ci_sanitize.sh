#!/usr/bin/env bash
# CI step: the whole GoogleTest suite (and the CLI tests, which run the instrumented `stray`)
# under AddressSanitizer + UndefinedBehaviorSanitizer. Built with clang-14 in the same tree as the
# fuzz targets (STRAY_FUZZ=ON implies STRAY_SANITIZE=ON), so CI compiles the libraries once for
# both steps; -O1 -g keeps stacks readable. Embree, TBB, OpenCV and assimp are not instrumented.
# STRAY_SANITIZED=1 lets the few slow Monte Carlo tests use fewer samples (same assertions).
# Usage: scripts/ci_sanitize.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-${STRAY_SANITIZE_BUILD_DIR:-$here/build-fuzz}}"

CC=clang-14 CXX=clang++-14 cmake -S "$here" -B "$build" -G Ninja -DSTRAY_FUZZ=ON -DSTRAY_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g"
cmake --build "$build" --target stray stray_tests --parallel "$(nproc)"

export STRAY_SANITIZED=1
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$here/tests/sanitizers/lsan.supp:${LSAN_OPTIONS:-}"
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" --timeout 900
