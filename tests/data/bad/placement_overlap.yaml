# expect: 10:5: A starts inside B BOX: A BOX shares 0.25 in^3 with it
lama: scene
include: [../../../scenes/little_robot_cell.yaml]
parts:
  - {name: A, material: steel, components: [{name: BOX, type: cuboid, size: [1, 1, 1]}]}
  - {name: B, material: steel, components: [{name: BOX, type: cuboid, size: [1, 1, 1]}]}
placements:
  # Two unit cubes on the table, the second half a cube into the first along x and y (A is
  # checked first: it starts inside B).
  - part: A
    constraints: ["(AGAINST (A BOX BOTTOM) (TABLE TOP))"]
    near: [0, 1.5, 0]
  - part: B
    constraints: ["(AGAINST (B BOX BOTTOM) (TABLE TOP))"]
    near: [0.5, 2.0, 0]
