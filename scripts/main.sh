#!/usr/bin/env bash
# The README's first command: set up, build, and run the piston assembly end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
echo "== lama check scenarios/piston_assembly.yaml"
./build/release/lama check scenarios/piston_assembly.yaml
