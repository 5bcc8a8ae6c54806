# expect: 10:17: radius of X: expected a finite length, got NaN
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - name: X
        type: cylinder
        length: 1
        radius: .nan
