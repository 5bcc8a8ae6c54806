# expect: 5:15: unknown material 'unobtainium' for part A (known: m)
materials: {m: {density: 1}}
parts:
  - name: A
    material: unobtainium
    components: [{name: X, type: cuboid, size: [1, 1, 1]}]
