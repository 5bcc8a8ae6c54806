# expect: 6:17: PISTON-PIN is not placed in the scene: give it a placement
lama: scenario
scene: ../../../scenes/enya15_parts.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PISTON-PIN] OBJ2: [ROD SMALL-END-HOLE])
