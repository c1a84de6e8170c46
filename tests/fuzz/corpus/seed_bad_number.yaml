# expect: bad_number.yaml:4:22: error: a parameter's value must be a number: '0.5m'
name: slider
parameters:
  - {name: l, value: 0.5m, unit: m}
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
