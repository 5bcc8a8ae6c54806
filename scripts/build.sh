#!/usr/bin/env bash
# Configures and builds LAMA into build/<name> (default: build/release).
#   scripts/build.sh [release|asan] [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."
kind="${1:-release}"
shift || true
jobs="$(nproc 2>/dev/null || echo 2)"
case "$kind" in
  release)
    # -g1 (line tables only) keeps backtraces readable and compiles about twice as fast as -g.
    cmake -S . -B build/release -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DLAMA_WERROR=ON "$@" >/dev/null
    cmake --build build/release -j"$jobs"
    ;;
  asan)
    # -Og -g1: UBSan at -O2 -g makes a translation unit compile 3x slower (34 s against 10 s for
    # planner/feedback/compiler.cc); -Og keeps the instrumented tests fast enough.
    cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-Og -g1 -DNDEBUG" -DLAMA_SANITIZE=ON -DLAMA_WERROR=ON \
      -DLAMA_BUILD_BENCH=OFF "$@" >/dev/null
    cmake --build build/asan -j"$jobs"
    ;;
  *)
    echo "usage: scripts/build.sh [release|asan]" >&2
    exit 2
    ;;
esac
