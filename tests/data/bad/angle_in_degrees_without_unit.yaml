# expect: 8:49: angles: 90 is more than a full turn (5156.6 deg: a number without a unit is radians); for degrees write '90 deg'
lama: scene
include: [../../../scenes/little_robot_cell.yaml]
parts:
  - {name: A, material: steel, components: [{name: BOX, type: cuboid, size: [1, 1, 1]}]}
placements:
  - part: A
    pose: {position: [0, 1.5, 0.5], angles: [0, 90, 0]}
