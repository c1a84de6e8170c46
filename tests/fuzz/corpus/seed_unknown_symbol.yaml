# expect: unknown_symbol.yaml:12:11: error: unknown symbol 'w' in x of point P: 'x + w'
name: slider
parameters:
  - {name: l, value: 0.5, unit: m}
coordinates:
  actuated:
    - {name: q, home: 0.3}
  dependent:
    - {name: x, home: 0.4}
points:
  A: [0, 0, q]
  P: [x + w, 0, 0]
constraints:
  - {distance: [A, P], length: l}
