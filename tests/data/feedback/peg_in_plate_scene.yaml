# The peg lying on the table, the plate standing on it between two stops.
lama: scene
units: in
include: [../../../scenes/little_robot_cell.yaml]
parts:
  - name: PEG
    material: steel
    components:
      - {name: SHANK, type: cylinder, radius: 0.125, length: 1.0}
  - name: BLOCK
    material: aluminium
    components:
      - {name: BODY, type: cuboid, size: [0.3, 0.75, 0.75]}
      - {name: HOLE, type: cylinder-hole, radius: 0.1255, length: 0.3,
         link: {to: BODY, angles: [0, pi/2, 0]}}
workcell:
  fixtures:
    - {name: STOP-A, size: [0.1, 0.75, 0.75], pose: {position: [0.21, 1.5, 0.375]},
       material: table-steel}
    - {name: STOP-B, size: [0.1, 0.75, 0.75], pose: {position: [-0.21, 1.5, 0.375]},
       material: table-steel}
placements:
  - part: BLOCK
    constraints: ["(AGAINST (BLOCK BOTTOM) (TABLE TOP))"]
    near: [0.0, 1.5, 0]
    uncertainty: {position: 0.02, angle: 1 deg}
  - part: PEG
    constraints: ["(AGAINST (PEG SIDE) (TABLE TOP))"]
    near: [0.0, -1.5, 0]
    angles: [0, pi/2, 0]
    uncertainty: {position: 0.02, angle: 2 deg}
