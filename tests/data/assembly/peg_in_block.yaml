# A peg lying on the table and a block standing with its hole upright (a new user's first try):
# no plan exists, since the hand turns only about the vertical. lama plan, lama compile and lama
# run must all exit 3 with the planner's reason (compile had complained that nothing was held).
lama: scenario
name: peg-in-block
scene: peg_in_block_scene.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PEG] OBJ2: [BLOCK HOLE])
goal:
  - (FITS-IN [PEG] [BLOCK HOLE])
