# expect: 8:9: hole HOLE (radius 0.2) is larger than its host CYL (radius 0.15)
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - {name: CYL, type: cylinder, radius: 0.15, length: 0.2}
      - name: HOLE
        type: cylinder-hole
        link: {to: CYL}
        radius: 0.2
        length: 0.2
