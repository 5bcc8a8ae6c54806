#!/usr/bin/env bash
# Builds the LLAMA reader + checker fuzzer with clang into build/fuzz and runs it.
#   scripts/fuzz.sh [SECONDS] [libFuzzer options...]     (default 30 s; CI runs it briefly)
#   scripts/fuzz.sh 300                                   (the 5-minute run of issue #4)
#   scripts/fuzz.sh 0 -runs=1000000                       (a fixed number of executions)
# New inputs go to build/fuzz/corpus; the seeds are tests/llama/fuzz/corpus, the golden programs
# and the example programs. A crash, hang (-timeout) or sanitizer report fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DLAMA_BUILD_FUZZ=ON -DLAMA_BUILD_TESTS=OFF -DLAMA_BUILD_BENCH=OFF >/dev/null
cmake --build build/fuzz -j"$jobs" --target llama_fuzzer
mkdir -p build/fuzz/corpus build/fuzz/artifacts
time_args=()
if [ "$seconds" != "0" ]; then time_args=(-max_total_time="$seconds"); fi
build/fuzz/tests/llama/fuzz/llama_fuzzer "${time_args[@]}" -timeout=10 -rss_limit_mb=2048 \
  -max_len=8192 -dict=tests/llama/fuzz/llama.dict -artifact_prefix=build/fuzz/artifacts/ \
  -print_final_stats=1 "$@" \
  build/fuzz/corpus tests/llama/fuzz/corpus tests/llama/golden scenarios/programs
