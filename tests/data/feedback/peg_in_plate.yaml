# A new user's assembly (written from the docs alone): a 0.25 in steel peg clamped in the vise
# and a 0.3 in aluminium plate with a hole of 0.0005 in radial clearance pushed onto it, the hand
# turned 90 degrees to hold the plate by its sides (two fixtures keep the fingers off the faces
# the hole goes through). Compiles; the tests check the names the predictions give the fingers.
lama: scenario
name: peg-in-plate
scene: peg_in_plate_scene.yaml
robot: ../../../robots/little_robot.yaml
description: |
  (INSERT OBJ1: [PEG] OBJ2: [BLOCK HOLE]
          SUCH-THAT: (FITS-IN OBJ1 OBJ2))
plan: |
  (GRASP OBJ: [PEG])
  (PLACE-IN-VISE OBJ: [PEG])
  (UNGRASP OBJ: [PEG])
  (GRASP OBJ: [BLOCK])
  (INSERT OBJ1: [PEG] OBJ2: [BLOCK HOLE]
          SUCH-THAT: (FITS-IN OBJ1 OBJ2))
  (UNGRASP OBJ: [BLOCK])
goal:
  - (FITS-IN [PEG] [BLOCK HOLE])
