#!/usr/bin/env bash
# Style and static checks.
#   scripts/lint.sh format   clang-format --dry-run on every C++ file (fails on a difference)
#   scripts/lint.sh tidy     clang-tidy on every C++ source (needs build/release/compile_commands.json)
#   scripts/lint.sh fix      clang-format -i on every C++ file
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-format}"
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cc' '*.h' '*.h.in' 2>/dev/null)
case "$mode" in
  format) clang-format --dry-run --Werror "${files[@]}" ;;
  fix) clang-format -i "${files[@]}" ;;
  tidy)
    mapfile -t sources < <(printf '%s\n' "${files[@]}" | grep '\.cc$')
    printf '%s\n' "${sources[@]}" | xargs -P "$(nproc)" -n 4 clang-tidy -p build/release --quiet
    ;;
  *) echo "usage: scripts/lint.sh [format|tidy|fix]" >&2; exit 2 ;;
esac
