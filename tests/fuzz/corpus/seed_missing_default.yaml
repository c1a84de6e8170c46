# expect: missing_default.yaml:4:5: error: parameter has no default value: 'l'
name: slider
parameters:
  - {name: l, unit: m}
coordinates:
  actuated:
    - {name: q, home: 0.3}
  dependent:
    - {name: x, home: 0.4}
points:
  A: [0, 0, q]
  P: [x, 0, 0]
constraints:
  - {distance: [A, P], length: l}
