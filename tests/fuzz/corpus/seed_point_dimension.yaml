# expect: point_dimension.yaml:11:6: error: a point needs exactly 3 coordinates [x, y, z], got 2: 'A'
name: slider
parameters:
  - {name: l, value: 0.5, unit: m}
coordinates:
  actuated:
    - {name: q, home: 0.3}
  dependent:
    - {name: x, home: 0.4}
points:
  A: [0, q]
  P: [x, 0, 0]
constraints:
  - {distance: [A, P], length: l}
