# expect: duplicate_name.yaml:5:12: error: duplicate name: 'l'
name: slider
parameters:
  - {name: l, value: 0.5, unit: m}
  - {name: l, value: 0.7, unit: m}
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
