# A shaft and a block with a hole, both too wide for the Little Robot's hand (opens 1.2 in) and its
# vise (opens 1.0 in): an insertion where neither part can be held or clamped (issue #8).
lama: scene
units: in
include: [../../../scenes/little_robot_cell.yaml]
parts:
  - name: SHAFT
    material: steel
    components:
      - name: BODY
        type: cylinder
        radius: 0.7
        length: 2.0
  - name: BLOCK
    material: steel
    components:
      - name: BODY
        type: cuboid
        size: [3.0, 3.0, 1.0]
      - name: BORE
        type: cylinder-hole
        radius: 0.701
        length: 1.0
        link: {to: BODY}
placements:
  - part: SHAFT
    constraints: ["(AGAINST (SHAFT BODY BOTTOM) (TABLE TOP))"]
    near: [-2.5, -2.5, 0]
  - part: BLOCK
    constraints: ["(AGAINST (BLOCK BODY BOTTOM) (TABLE TOP))"]
    near: [-1.5, 2.5, 0]
