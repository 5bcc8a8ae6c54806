#!/usr/bin/env bash
# The README's first command: set up, build, and run the piston assembly as far as it goes end to
# end today: the scenario checked, its plan completed by the Assembly Planner (Fig 1.7 -> Fig 1.8),
# and the plan's rod-on-pin insertion compiled by the feedback planner and run on the simulated
# Little Robot with validation, video and report (build/main_run/report.html).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
echo "== lama check scenarios/piston_assembly.yaml"
./build/release/lama check scenarios/piston_assembly.yaml
echo "== lama plan scenarios/piston_assembly.yaml --explain"
./build/release/lama plan scenarios/piston_assembly.yaml --explain
echo "== lama run scenarios/rod_on_pin.yaml --video --out build/main_run"
./build/release/lama run scenarios/rod_on_pin.yaml --seed 1 --video --out build/main_run
echo "report: build/main_run/report.html"
