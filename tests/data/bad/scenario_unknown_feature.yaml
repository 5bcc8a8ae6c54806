# expect: 6:53: unknown feature FRONT of PISTON BODY (a cylinder has TOP, BOTTOM, SIDE, CENTER)
lama: scenario
scene: ../../../scenes/piston_start.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (GRASP OBJ: [PISTON] SUCH-THAT (FACING+ ([PISTON] FRONT) DOWN))
