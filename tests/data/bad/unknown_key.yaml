# expect: 6:42: unknown key 'sise' in component; expected one of: name, aliases, type, size
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components: [{name: X, type: cuboid, sise: [1, 1, 1]}]
