# expect: 7:24: duplicate key 'radius' in this mapping (first at line 6, column 28): a key may appear once; remove one of them
materials: {m: {density: 1}}
parts:
  - name: PIN
    material: m
    components: [{name: P, radius: 0.0805, type: cylinder,
                       radius: 0.2, length: 0.55}]
