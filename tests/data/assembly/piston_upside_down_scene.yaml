# The piston assembly's start with the piston standing on its skirt, cavity down: the hand cannot
# turn it over, so the rod has no path into the cavity (thesis VI.2, Fig 6.2).
lama: scene
units: in
include: [../../../scenes/enya15_parts.yaml, ../../../scenes/little_robot_cell.yaml]
workcell:
  fixtures:
    - name: ROD-STAND-A
      size: [0.3, 0.1, 0.12]
      pose: {position: [-1.5, 0.194, 0.06]}
      material: table-steel
    - name: ROD-STAND-B
      size: [0.3, 0.1, 0.12]
      pose: {position: [-1.5, -0.194, 0.06]}
      material: table-steel
placements:
  - part: PISTON-PIN
    constraints: ["(AGAINST (PISTON-PIN SIDE) (TABLE TOP))"]
    near: [0.0, -1.5, 0]
    angles: [0, pi/2, 0]
    uncertainty: {position: 0.02, angle: 2 deg}
  - part: PISTON
    constraints: ["(AGAINST (PISTON BODY BOTTOM) (TABLE TOP))"]   # on its skirt, cavity down
    near: [1.0, -1.5, 0]
    uncertainty: {position: 0.02, angle: 5 deg}
  - part: PISTON-ROD
    constraints: ["(AGAINST (ROD PIN-END-CYL SIDE) (TABLE TOP))"]
    near: [-1.5, 0.0, 0]
    uncertainty: {position: 0.01, angle: 1 deg}
