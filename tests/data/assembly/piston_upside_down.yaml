# Fig 1.7's description with the piston standing cavity down (see the scene).
lama: scenario
name: piston-upside-down
scene: piston_upside_down_scene.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PISTON-PIN]
          OBJ2: [PISTON PIN-HOLE]
          SUCH-THAT: (PARTLY (FITS-IN OBJ1 OBJ2)))
  (INSERT OBJ1: [PISTON-PIN]
          OBJ2: [ROD SMALL-END-HOLE])
  (PUSH-INTO OBJ1: [PISTON-PIN]
             OBJ2: (AND [PISTON PIN-HOLE] [ROD SMALL-END]))
