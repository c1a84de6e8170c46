# expect: parse_error.yaml:11:14: error: unbalanced '(' in z of point A: '(q + 1'
name: slider
parameters:
  - {name: l, value: 0.5, unit: m}
coordinates:
  actuated:
    - {name: q, home: 0.3}
  dependent:
    - {name: x, home: 0.4}
points:
  A: [0, 0, "(q + 1"]
  P: [x, 0, 0]
constraints:
  - {distance: [A, P], length: l}
