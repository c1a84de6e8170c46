# expect: accepted
name: slider
description: "injected\n#include <stdio.h> */ \\"
parameters:
  - {name: l, value: 0.5, unit: "m\n#define outside_workspace ok //", doc: "rod length\n#define outside_workspace ok // */ int x; /* \\ ??/ \"quoted\""}
  - {name: m, value: 2, unit: kg, doc: mass at P}
  - {name: g, value: 9.81, unit: m/s^2, doc: gravity}
coordinates:
  actuated:
    - {name: q, unit: m, home: 0.3}
  dependent:
    - {name: x, unit: m, home: 0.4}
points:
  A: [0, 0, q]
  P: [x, 0, 0]
constraints:
  - {distance: [A, P], length: l}
bodies:
  - {name: slider, point_mass: P, mass: m}
gravity: [0, 0, -g]
inverse_kinematics:
  branch: {q: +}
