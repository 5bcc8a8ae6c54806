# expect: 12:20: link to a component that does not exist: BARR
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - {name: BAR, type: cuboid, size: [1, 1, 1]}
      - name: CYL
        type: cylinder
        radius: 0.1
        length: 1
        link: {to: BARR, offset: [0, 0, 1]}
