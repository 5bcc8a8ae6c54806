# The piston subassembly of the ENYA 15-III model aircraft engine (thesis I.1, Fig 1.1):
# piston-rod, piston-pin, piston. Format: docs/scenes.md. Lengths in inches, angles in radians
# unless a unit is written.
#
# Where each number comes from:
#   [T]   the thesis, verbatim (II.3's piston-rod; I.1's 0.0005 in radial clearance)
#   [E]   the ENYA 15-III's published figures (bore 15.0 mm, 2.49 cc, stroke 14.1 mm)
#   [C]   chosen here: plausible for the engine and made consistent with [T] and [E]; each says why
lama: scene
units: in

include: [materials.yaml]   # aluminium, steel, cast-iron and their friction

parts:
  - name: PISTON-ROD
    aliases: [ROD]
    material: aluminium
    note: thesis II.3, every number [T]
    components:
      - name: BAR
        aliases: [ROD-BAR]
        type: cuboid
        size: [0.2, 0.2, 0.62]                        # [T] (OBJECT (TYPE RECT) (X 0.2) (Y 0.2) (Z 0.62))
      - name: SHAFT-END-CYL
        aliases: [SHAFT-END, BIG-END]
        type: cylinder
        radius: 0.156                                 # [T]
        length: 0.114                                 # [T]
        link: {to: BAR, offset: [0, 0, 0.466], angles: [0, pi/2, 0]}   # [T] 0.466 = 0.62/2 + 0.156
      - name: SHAFT-END-HOLE
        type: cylinder-hole
        radius: 0.089                                 # [T]
        length: 0.114                                 # [T]
        link: {to: SHAFT-END-CYL}                     # [T] (LINK SHAFT-END-HOLE SHAFT-END-CYL)
      - name: PIN-END-CYL
        aliases: [PIN-END, SMALL-END]
        type: cylinder
        radius: 0.134                                 # [T]
        length: 0.16                                  # [T]
        link: {to: BAR, offset: [0, 0, -0.444], angles: [0, pi/2, 0]}  # [T] 0.444 = 0.62/2 + 0.134
      - name: PIN-END-HOLE
        aliases: [SMALL-END-HOLE]
        type: cylinder-hole
        radius: 0.081                                 # [T]
        length: 0.16                                  # [T]
        link: {to: PIN-END-CYL}                       # [T]

  - name: PISTON-PIN
    aliases: [PIN]
    material: steel
    components:
      - name: PIN
        type: cylinder
        radius: 0.0805      # [T] 0.081 - 0.0005: radial clearance 0.0005 in in the rod's pin-end hole (I.1)
        length: 0.55        # [C] a little under the piston's 0.589 in diameter, so the pin's ends
                            #     sit 0.0195 in inside the skirt when centered (no circlips modeled)

  - name: PISTON
    material: cast-iron
    note: >-
      Piston frame at the body's center; TOP is the crown (Fig 1.8 grasps the piston with its TOP
      facing DOWN so that the cavity faces up, I.1). The cavity opens at the BOTTOM.
    components:
      - name: BODY
        type: cylinder
        radius: 0.2945      # [E] 15.0 mm bore = 0.5906 in; the piston 0.0008 in under it on radius
        length: 0.55        # [C] 14 mm: about the stroke, as in the engine's drawings
      - name: PIN-HOLE
        type: cylinder-hole
        radius: 0.081       # [C] the same fit as the rod's small end (0.0005 in radial clearance)
        length: 0.589       # through both bosses: the body's diameter
        mouth_chamfer: {size: 0.015, at: [-0.2345]}
                            # [C] the far boss's mouth into the cavity (docs/scenes.md). Pushed
                            #     across the cavity (Fig 1.8's PUSH-INTO), the pin droops in the near
                            #     boss by its clearance, 2 x 0.0005 / 0.06 rad, and its tip meets the
                            #     far boss 0.008 in low: a sharp bore stops it. The near boss (x > 0,
                            #     where the pin goes in first) stays sharp: a chamfer there shortens
                            #     the 0.06 in the piston hangs on and it creeps along the pin 0.03
                            #     in more (measured). The pin stays sharp for the rod-on-pin study.
        link: {to: BODY, offset: [0, 0, -0.025], angles: [0, pi/2, 0]}
                            # [C] axis along the body's x (FRONT), 0.25 in from the open end, so that
                            #     the rod's small end (radius 0.134) clears the crown by 0.066 in
      # The cavity of Fig 2.1: an elongated section made of a cuboid and two cylindrical holes,
      # narrow along the pin (x), leaving the pin bosses, and long across it (y). [C] Its width
      # along the pin follows from the thesis's numbers: after the pin's partial insertion of
      # 0.25 in (Fig 1.8) the pin must stand into the cavity by the rod's small end (0.16 in, [T])
      # plus its bar's overhang (0.02 each side, [T]) and a margin, and the rod must still get
      # down beside the pin's tip, its bar 0.2 wide, 0.038 in out from it: bosses 0.06 in thick
      # (half-width 0.2345) leave the pin 0.19 in into the cavity and 0.041 in to spare. y: the
      # box's 0.13 half-length and the circles 0.045 off the axis give the small end (radius
      # 0.134) room for DROP-INTO's sideways shift; the skirt is 0.015 in thick at y, 0.026 at the
      # box's corners. Depth 0.45 leaves a 0.10 in crown. Measured with it (2026-12-20): the first
      # half (piston_on_pin) meets its goal on seeds 1..10; the whole plan compiles, and without
      # noise the rod goes onto the pin's tip, but the piston, hanging tilted 0.016 rad on its one
      # thin boss, creeps along the pin in the simulator meanwhile (docs/physics.md, Limits), so
      # the rod's last push misses the boss it is aimed at.
      - name: CAVITY-BOX
        type: cuboid-hole
        size: [0.469, 0.26, 0.45]
        link: {to: BODY, offset: [0, 0, -0.05]}
      - name: CAVITY-LEFT
        type: cylinder-hole
        radius: 0.2345
        length: 0.45
        link: {to: BODY, offset: [0, 0.045, -0.05]}
      - name: CAVITY-RIGHT
        type: cylinder-hole
        radius: 0.2345
        length: 0.45
        link: {to: BODY, offset: [0, -0.045, -0.05]}
