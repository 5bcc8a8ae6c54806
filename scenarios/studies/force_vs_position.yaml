# The thesis's central claim (I.1, V.1), measured: with positional accuracy 0.005 in and a fit of
# 0.0005 in radial clearance, a position-only program rarely puts the rod's small-end hole on the
# pin, and the force-feedback program the feedback planner generates nearly always does. Both arms
# meet the same errors in the same replicate (common random numbers, docs/montecarlo.md).
# Format: docs/montecarlo.md.
#
#   lama montecarlo --study scenarios/studies/force_vs_position.yaml --out force_vs_position
#
# The force arm has no program file: it runs the scenario's plan compiled by `lama compile` for
# each cell's world, so its thresholds, ranges and checks follow the cell's clearance. The
# position arm is the hand-written program that moves to the nominal pose and pushes. The
# clearance of 0.001 in is a second cell to show the trend (the position-only program needs
# errors below the clearance).
lama: study
name: force-vs-position
scenario: ../rod_on_pin.yaml
seed: 1
trials: 50              # per arm and grid cell
grid:
  accuracy: [0.005]     # in: the Little Robot's positioning accuracy (thesis I.1)
  clearance: [0.0005, 0.001]   # in, radial: the rod's pin-end hole on the piston-pin (I.1)
arms:
  - name: force         # generated: the plan compiled per world (lama compile)
  - name: position
    program: ../programs/rod_on_pin_position.llama
