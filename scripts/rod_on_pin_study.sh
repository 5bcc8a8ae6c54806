#!/usr/bin/env bash
# Runs both rod-on-pin example programs (scenarios/programs/) for seeds 1..N and prints how many
# runs met the scenario's goal (FITS-IN on the true final poses) - issue #4's comparison of
# force feedback with position only.
#   scripts/rod_on_pin_study.sh [ROBOT] [N]      (default: simulated 20)
# With the Bullet robot of issue #3 (ROBOT=simulated) the force-feedback program meets the
# goal in 19 of 20 seeds and the position-only one in none (tests/e2e/rod_on_pin_study_*). The
# kinematic robot models no holes, so both fail there.
set -euo pipefail
cd "$(dirname "$0")/.."
robot="${1:-simulated}"
seeds="${2:-20}"
lama="${LAMA:-build/release/lama}"
for program in rod_on_pin_force rod_on_pin_position; do
  met=0
  for seed in $(seq 1 "$seeds"); do
    out="$("$lama" exec "scenarios/programs/$program.llama" --scenario scenarios/rod_on_pin.yaml \
      --robot "$robot" --seed "$seed" --json 2>/dev/null || true)"
    if grep -q '"goal_met": true' <<<"$out"; then met=$((met + 1)); fi
  done
  echo "$program: goal met in $met of $seeds seeds ($robot robot)"
done
