# expect: 6:3: unclosed '(': no matching ')' before the end of the text
lama: scenario
scene: ../../../scenes/piston_start.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PISTON-PIN] OBJ2: [PISTON PIN-HOLE]
