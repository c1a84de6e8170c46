# expect: unknown_frame.yaml:12:14: error: unknown frame: 'plate'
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
  P: {frame: plate, at: [x, 0, 0]}
constraints:
  - {distance: [A, P], length: l}
