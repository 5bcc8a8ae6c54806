# The piston assembly of the thesis (I.1, I.3): insert the pin partway into the piston, place the
# rod's small end on the pin inside the piston, push the pin through the rod and the piston.
# Format: docs/scenarios.md.
lama: scenario
name: piston-assembly
scene: ../scenes/piston_start.yaml
robot: ../robots/little_robot.yaml

# Fig 1.7, the initial assembly description (the scan's "ININSERT" is INSERT).
description: |
  (INSERT OBJ1: [PISTON-PIN]
          OBJ2: [PISTON PIN-HOLE]
          SUCH-THAT: (PARTLY (FITS-IN OBJ1 OBJ2)))
  (INSERT OBJ1: [PISTON-PIN]
          OBJ2: [ROD SMALL-END-HOLE])
  (PUSH-INTO OBJ1: [PISTON-PIN]
             OBJ2: (AND [PISTON PIN-HOLE] [ROD SMALL-END]))

# Fig 1.8, the complete assembly plan the Assembly Planner should produce.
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
  (GRASP OBJ: [ROD]
         SUCH-THAT: (FACING+ ([ROD-BAR] TOP) UP))
  (INSERT OBJ1: [PISTON-PIN]
          OBJ2: [ROD SMALL-END-HOLE])
  (UNGRASP OBJ: [ROD])
  (GRASP OBJ: [PISTON])
  (REMOVE-FROM-VISE OBJ: [PISTON])
  (PUSH-INTO OBJ: [PISTON-PIN]
             SUCH-THAT: (AND (FITS-IN [PISTON-PIN] [PISTON PIN-HOLE])
                             (FITS-IN [PISTON-PIN] [ROD SMALL-END])))
  (UNGRASP OBJ: [PISTON])

# What the final state must satisfy, checked on the true poses.
goal:
  - (FITS-IN [PISTON-PIN] [PISTON PIN-HOLE])
  - (FITS-IN [PISTON-PIN] [ROD SMALL-END-HOLE])
