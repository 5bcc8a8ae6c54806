# The rod held in the hand by its shaft end, its small-end hole in front of the tip of the pin,
# which is clamped in the vise: the situation of the rod-on-pin insertion (thesis V.4, Fig 5.1)
# without the piston. Used by the LLAMA examples and the physics calibration.
lama: scene
units: in
include: [enya15_parts.yaml, little_robot_cell.yaml]

workcell:
  vise:
    pivot: [2.0, 0.0, 1.0]
    angle: 0 deg
    opening: 0.161              # closed on the pin (diameter 0.161)
    jaw: {size: [0.2, 0.3, 0.4]}
    pedestal: {size: [0.3, 1.0, 0.65], center: [1.85, 0.0, 0.325]}
    material: vise-steel
  # The hand: the small end's center 0.13 in beyond the pin's tip along T's x (its face 0.05 in
  # clear of the tip), on the pin's axis; fingers on the shaft end's flat faces (g = 0.114).
  hand: {position: [2.48, 0.0, 1.844], angle: 0, opening: 0.114}

placements:
  - part: PISTON-PIN
    frame: VISE
    # Axis along V's x; 0.2 in clamped between the jaws (V x in [-0.2, 0]), 0.35 in sticking out.
    pose: {position: [0.075, 0, 0], angles: [0, pi/2, 0]}
    uncertainty: {position: 0.002, angle: 0.2 deg}
  - part: PISTON-ROD
    frame: HAND
    # Upright (bar along H's z), the finger tips 0.40 in above the bar's center: on the shaft
    # end's faces, above the bar's top (0.31).
    pose: {position: [0, 0, -0.40]}
    uncertainty: {position: 0.003, angle: 0.3 deg}
  - part: PISTON
    constraints: ["(AGAINST (PISTON BODY TOP) (TABLE TOP))"]
    near: [1.0, -1.5, 0]
