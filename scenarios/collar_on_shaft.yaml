# Slide a shaft collar onto a shaft clamped in the vise: the second assembly of the testbed
# (issue #8), planned from its description, compiled by the feedback planner and run on the
# simulated Little Robot like the rod-on-pin. Format: docs/scenarios.md.
lama: scenario
name: collar-on-shaft
scene: ../scenes/collar_over_shaft.yaml
robot: ../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [SHAFT] OBJ2: [COLLAR BORE])
goal:
  - (FITS-IN [SHAFT] [COLLAR BORE])
