# The first half of the piston plan (thesis Fig 1.8, steps 1-6): pick the pin up from the table,
# clamp it in the vise, pick the piston up by its body (its crown down, the cavity up) and put its
# pin-hole partly onto the pin. Every motion is compiled from the state the previous steps leave
# (docs/strategies.md, "Plan steps and the plan's state"). Format: docs/scenarios.md.
lama: scenario
name: piston-on-pin
scene: ../scenes/piston_start.yaml
robot: ../robots/little_robot.yaml

description: |
  (INSERT OBJ1: [PISTON-PIN]
          OBJ2: [PISTON PIN-HOLE]
          SUCH-THAT: (PARTLY (FITS-IN OBJ1 OBJ2)))

plan: |
  (GRASP OBJ: [PISTON-PIN])
  (PLACE-IN-VISE OBJ: [PISTON-PIN])
  (UNGRASP OBJ: [PISTON-PIN])
  (GRASP OBJ: [PISTON]
         SUCH-THAT (FACING+ ([PISTON] TOP) DOWN))
  (INSERT OBJ1: [PISTON-PIN]
          OBJ2: [PISTON PIN-HOLE]
          SUCH-THAT: (PARTLY (FITS-IN OBJ1 OBJ2) 0.25))
  (UNGRASP OBJ: [PISTON])

# The pin 0.25 in into the piston's pin-hole, within the accuracy of the push.
goal:
  - (PARTLY (FITS-IN [PISTON-PIN] [PISTON PIN-HOLE]) 0.2 0.3)
