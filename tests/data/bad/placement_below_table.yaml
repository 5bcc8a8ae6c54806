# expect: 8:5: A starts at (0, 1.5, -2) in, below the top of the table (12 x 12 in, its top at z 0)
lama: scene
include: [../../../scenes/little_robot_cell.yaml]
parts:
  - {name: A, material: steel, components: [{name: BOX, type: cuboid, size: [1, 1, 1]}]}
placements:
  # Under the table, clear of it: no world to run (the part would fall forever).
  - part: A
    pose: {position: [0, 1.5, -2]}
