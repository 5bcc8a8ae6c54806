#!/usr/bin/env bash
# The README's second command (and exactly what CI runs): set up, build, and run the whole test
# suite - first under AddressSanitizer + UndefinedBehaviorSanitizer (without the `slow` and `heavy`
# labels: whole simulated runs by the dozen), then the warnings-as-errors
# release build with the style check. The last ctest summary line is the release run's.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc 2>/dev/null || echo 2)"
bash scripts/setup.sh

echo "== style: clang-format"
bash scripts/lint.sh format

echo "== build and test under ASan + UBSan"
bash scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j"$jobs" -LE "slow|heavy"

echo "== fuzz the LLAMA reader and checker briefly (clang, libFuzzer + ASan + UBSan)"
bash scripts/fuzz.sh 30

echo "== build (warnings are errors) and test"
bash scripts/build.sh release
ctest --test-dir build/release --output-on-failure -j"$jobs"
