# expect: 6:18: unknown part CRANKSHAFT (the scene has PISTON-ROD, PISTON-PIN, PISTON)
lama: scenario
scene: ../../../scenes/piston_start.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [CRANKSHAFT] OBJ2: [PISTON PIN-HOLE])
