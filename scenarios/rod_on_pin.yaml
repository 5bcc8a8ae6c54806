# Put the rod's small-end hole on the pin held in the vise (thesis V.4 without the piston): the
# peg-in-hole of I.1 with 0.0005 in radial clearance and 0.005 in positioning accuracy.
lama: scenario
name: rod-on-pin
scene: ../scenes/rod_over_pin.yaml
robot: ../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD SMALL-END-HOLE])
goal:
  - (FITS-IN [PISTON-PIN] [ROD SMALL-END-HOLE])
