# expect: 15:5: PISTON-PIN starts inside VISE-JAW+: PISTON-PIN PIN shares 7.94e-05 in^3 with it (the vise starts 0.15 in open: open it to the part's width)
lama: scene
units: in
include: [../../../scenes/enya15_parts.yaml, ../../../scenes/little_robot_cell.yaml]
workcell:
  vise:
    pivot: [2.0, 0.0, 1.0]
    angle: 0 deg
    # Narrower than the pin (diameter 0.161) placed between them: the jaws start inside it.
    opening: 0.15
    jaw: {size: [0.2, 0.3, 0.4]}
    pedestal: {size: [0.3, 1.0, 0.65], center: [1.85, 0.0, 0.325]}
    material: vise-steel
placements:
  - part: PISTON-PIN
    frame: VISE
    pose: {position: [0.075, 0, 0], angles: [0, pi/2, 0]}
  - part: PISTON-ROD
    constraints: ["(AGAINST (PISTON-ROD BAR BACK) (TABLE TOP))"]
    near: [-1.5, 0, 0]
