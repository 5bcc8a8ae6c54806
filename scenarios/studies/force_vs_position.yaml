# The thesis's central claim (I.1, V.1), measured: with positional accuracy 0.005 in and a fit of
# 0.0005 in radial clearance, a position-only program rarely puts the rod's small-end hole on the
# pin, and a force-feedback program nearly always does. Both arms meet the same errors in the same
# replicate (common random numbers, docs/montecarlo.md). Format: docs/montecarlo.md.
#
#   lama montecarlo --study scenarios/studies/force_vs_position.yaml --out force_vs_position
#
# The arms are the hand-written programs until `lama compile` (issue #7) generates the
# force-feedback one from the scenario; the clearance of 0.001 in is a second cell to show the
# trend (the position-only program needs errors below the clearance).
lama: study
name: force-vs-position
scenario: ../rod_on_pin.yaml
seed: 1
trials: 20              # per arm and grid cell
grid:
  accuracy: [0.005]     # in: the Little Robot's positioning accuracy (thesis I.1)
  clearance: [0.0005, 0.001]   # in, radial: the rod's pin-end hole on the piston-pin (I.1)
arms:
  - name: force
    program: ../programs/rod_on_pin_force.llama
  - name: position
    program: ../programs/rod_on_pin_position.llama
