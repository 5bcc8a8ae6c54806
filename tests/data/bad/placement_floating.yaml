# expect: 9:5: A starts in the air: it falls 0.3 in before it meets anything
lama: scene
include: [../../../scenes/little_robot_cell.yaml]
parts:
  - {name: A, material: steel, components: [{name: BOX, type: cuboid, size: [1, 1, 1]}]}
placements:
  # A unit cube whose centre is 0.8 in over the table: its bottom 0.3 in up, nothing under it
  # (the physics would drop it at the first step).
  - part: A
    pose: {position: [0, 1.5, 0.8]}
