#!/usr/bin/env bash
# CI step: build the libFuzzer targets of tests/fuzz with clang-14 (address + undefined sanitizers,
# STRAY_FUZZ=ON) and run each for a bounded time on a scratch copy of its seed corpus
# (tests/fuzz/corpus/<target>/, so the repository is not modified). Fails on any crash, leak,
# sanitizer report, uncaught exception other than stray::InputError, timeout or out-of-memory.
# Usage: scripts/ci_fuzz.sh [BUILD_DIR]   (env: STRAY_FUZZ_SECONDS, default 60 per target)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-${STRAY_FUZZ_BUILD_DIR:-$here/build-fuzz}}"
seconds="${STRAY_FUZZ_SECONDS:-60}"
targets=(fuzz_toms_grid fuzz_csv_grid fuzz_catalog fuzz_scenario fuzz_lens_scatter fuzz_lens_file fuzz_checkpoint)

CC=clang-14 CXX=clang++-14 cmake -S "$here" -B "$build" -G Ninja -DSTRAY_FUZZ=ON -DSTRAY_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g"
cmake --build "$build" --target "${targets[@]}" --parallel "$(nproc)"

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$here/tests/sanitizers/lsan.supp:${LSAN_OPTIONS:-}"
failed=()
for t in "${targets[@]}"; do
  mkdir -p "$scratch/$t/corpus" "$scratch/$t/artifacts"
  cp "$here/tests/fuzz/corpus/$t/"* "$scratch/$t/corpus/"
  echo "== $t: ${seconds} s"
  if ! "$build/tests/fuzz/$t" "$scratch/$t/corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$scratch/$t/artifacts/" >"$scratch/$t/log.txt" 2>&1; then
    tail -n 60 "$scratch/$t/log.txt"
    for a in "$scratch/$t/artifacts/"*; do
      [ -e "$a" ] || continue
      echo "-- finding $(basename "$a") (base64):"
      base64 -w 100 "$a" | head -n 40
    done
    failed+=("$t")
  else
    grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)" "$scratch/$t/log.txt" || true
  fi
done
if ((${#failed[@]})); then
  echo "fuzzing found problems in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzzing: no findings in ${targets[*]}"
