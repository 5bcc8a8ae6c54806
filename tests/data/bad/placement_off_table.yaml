# expect: 8:5: A starts at (20, 0, 0.5) in, off the table (12 x 12 in, its top at z 0)
lama: scene
include: [../../../scenes/little_robot_cell.yaml]
parts:
  - {name: A, material: steel, components: [{name: BOX, type: cuboid, size: [1, 1, 1]}]}
placements:
  # Beside the 12 in table, at its height.
  - part: A
    pose: {position: [20, 0, 0.5]}
