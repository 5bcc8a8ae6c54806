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
    cmake -S . -B build/release -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLAMA_WERROR=ON "$@" >/dev/null
    cmake --build build/release -j"$jobs"
    ;;
  asan)
    cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLAMA_SANITIZE=ON -DLAMA_WERROR=ON \
      -DLAMA_BUILD_BENCH=OFF "$@" >/dev/null
    cmake --build build/asan -j"$jobs"
    ;;
  *)
    echo "usage: scripts/build.sh [release|asan]" >&2
    exit 2
    ;;
esac
