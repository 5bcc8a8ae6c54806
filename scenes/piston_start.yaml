# Start of the piston assembly (thesis I.1, Fig 1.7): the three ENYA 15-III parts on the table of
# the Little Robot's workcell, each at a nominal pose with the uncertainty of V.2.1.
lama: scene
units: in
include: [enya15_parts.yaml, little_robot_cell.yaml]

workcell:
  fixtures:
    # A stand that keeps the rod upright on its small end, as Fig 4.20 has it: two blocks either
    # side of the pin-end cylinder, 0.01 in clear of it.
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
    angles: [0, pi/2, 0]          # lying along T's x
    uncertainty: {position: 0.02, angle: 2 deg}
  - part: PISTON
    constraints: ["(AGAINST (PISTON BODY TOP) (TABLE TOP))"]   # standing on its crown, cavity up
    near: [1.0, -1.5, 0]
    # 1 deg about its axis: the pin-hole's direction has to be known well inside DROP-INTO's
    # 0.1 rad (5.7 deg) tilt; at 5 deg the tilt could be anywhere from 0.01 to 0.19 rad.
    uncertainty: {position: 0.02, angle: 1 deg}
  - part: PISTON-ROD
    constraints: ["(AGAINST (ROD PIN-END-CYL SIDE) (TABLE TOP))"]  # upright in the stand
    near: [-1.5, 0.0, 0]
    uncertainty: {position: 0.01, angle: 1 deg}
