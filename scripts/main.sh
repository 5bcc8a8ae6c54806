#!/usr/bin/env bash
# The README's first command: set up, build, and run the piston assembly end to end: the scenario
# checked, its plan completed by the Assembly Planner (Fig 1.7 -> Fig 1.8), and the whole plan
# compiled by the feedback planner into a LLAMA program and run on the simulated Little Robot
# under default noise, validated against the predictions, with video and report
# (build/main_run/report.html). Exit 0 only when the assembly goal is met and validation passed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
echo "== lama check scenarios/piston_assembly.yaml"
./build/release/lama check scenarios/piston_assembly.yaml
echo "== lama plan scenarios/piston_assembly.yaml --explain"
./build/release/lama plan scenarios/piston_assembly.yaml --explain
echo "== lama run scenarios/piston_assembly.yaml --seed 1 --video --out build/main_run"
./build/release/lama run scenarios/piston_assembly.yaml --seed 1 --video --out build/main_run
echo "report: build/main_run/report.html"
