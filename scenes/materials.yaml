# Materials and friction shared by the testbed's scenes. Format: docs/scenes.md.
# Densities in g/cm^3; friction as Coulomb coefficients between two materials.
lama: scene

materials:
  aluminium: {density: 2.70}      # the piston-rod: ENYA rods are forged aluminium alloy
  steel: {density: 7.85}          # the piston-pin: hardened steel
  cast-iron: {density: 7.20}      # the piston: the plain-bearing ENYA pistons are cast iron
  table-steel: {density: 7.85}    # the xy table
  vise-steel: {density: 7.85}     # the vise jaws (serrated)
  finger-rubber: {density: 1.20}  # the hand's finger pads

friction:
  default: 0.3
  pairs:
    # Lightly oiled metal on metal (handbook values: lubricated steel on steel about 0.15, dry
    # steel on aluminium 0.47-0.61).
    - [steel, cast-iron, 0.15]        # pin in the piston's pin-hole
    - [steel, aluminium, 0.20]        # pin in the rod's small end (oiled)
    - [steel, steel, 0.15]
    - [cast-iron, aluminium, 0.20]    # rod against the piston's cavity wall
    - [vise-steel, steel, 0.60]       # serrated jaws grip
    - [vise-steel, cast-iron, 0.60]
    - [vise-steel, aluminium, 0.60]
    - [finger-rubber, aluminium, 0.90]
    - [finger-rubber, steel, 0.90]
    - [finger-rubber, cast-iron, 0.90]
    - [table-steel, steel, 0.25]
    - [table-steel, aluminium, 0.30]
    - [table-steel, cast-iron, 0.25]
