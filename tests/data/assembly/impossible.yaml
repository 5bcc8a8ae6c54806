# An impossible assembly description: insert a shaft that neither the hand nor the vise can take
# into a block that neither can take either. `lama plan` must exit 3 and say why.
lama: scenario
name: impossible-insert
scene: impossible_scene.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [SHAFT]
          OBJ2: [BLOCK BORE])
