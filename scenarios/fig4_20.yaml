# Thesis IV.8 and Fig 4.20: grasp the rod standing on the table and bring it to the start of its
# insertion onto the pin, which is held in the vise with the piston on it. `lama grasps` lists the
# rod's grasp sets here (IV.8); `lama path` plans the move (Fig 4.23), e.g. to the insertion start
# with the pin-end's hole 0.01 in in front of the pin's tip on its axis:
#   lama path scenarios/fig4_20.yaml --part ROD --to 2.44,0,1.444
# Format: docs/scenarios.md.
lama: scenario
name: fig4-20
scene: ../scenes/fig4_20.yaml
robot: ../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD SMALL-END-HOLE])
goal:
  - (FITS-IN [PISTON-PIN] [ROD SMALL-END-HOLE])
