# expect: unknown_key.yaml:4:27: error: unknown key in a parameter: 'units'
name: slider
parameters:
  - {name: l, value: 0.5, units: m}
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
