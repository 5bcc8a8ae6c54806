# A second assembly of a different part family for the testbed (issue #8): a steel shaft and an
# aluminium shaft collar with a set-screw boss, the collar to be slid onto the shaft. Format:
# docs/scenes.md. Lengths in inches. Every number is chosen here [C]: the fit is as tight as the
# piston's in proportion (0.001 in radial clearance on a 0.3 in shaft), but the parts are about
# twice the size of the piston-pin and the rod's small end, so every distance the planner derives
# differs from the rod-on-pin's.
lama: scene
units: in

include: [materials.yaml]

parts:
  - name: SHAFT
    material: steel
    components:
      - name: SHAFT
        type: cylinder
        radius: 0.150       # [C] a 0.3 in shaft
        length: 0.80        # [C]

  - name: COLLAR
    material: aluminium
    components:
      - name: BOSS
        type: cuboid
        size: [0.2, 0.25, 0.4]                        # [C] the set-screw boss; the hand holds it
      - name: RING
        type: cylinder
        radius: 0.22                                  # [C]
        length: 0.3                                   # [C] 0.05 in wider than the boss either side
        link: {to: BOSS, offset: [0, 0, -0.42], angles: [0, pi/2, 0]}   # 0.42 = 0.4/2 + 0.22
      - name: BORE
        type: cylinder-hole
        radius: 0.151                                 # [C] 0.001 in radial clearance
        length: 0.3
        link: {to: RING}
