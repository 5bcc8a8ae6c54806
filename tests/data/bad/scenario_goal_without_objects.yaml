# expect: 8:12: FITS-IN: expected an object reference [PART] or [PART COMPONENT] (a goal has no operation arguments to name)
lama: scenario
scene: ../../../scenes/piston_start.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PISTON-PIN] OBJ2: [PISTON PIN-HOLE])
goal: |
  (FITS-IN OBJ1 OBJ2)
