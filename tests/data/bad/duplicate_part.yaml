# expect: 7:11: duplicate part name A (also defined at
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components: [{name: X, type: cuboid, size: [1, 1, 1]}]
  - name: a
    material: m
    components: [{name: X, type: cuboid, size: [1, 1, 1]}]
