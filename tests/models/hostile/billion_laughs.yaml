# expect: error 3:21 a model file has at most 200000 YAML nodes (an alias counts each time 
description_extra_do_not_use: 0
x0: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
x1: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
x2: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
x3: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
x4: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
x5: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
x6: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
x7: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
name: slider
description: one cart on a vertical rail driving a point on a horizontal line through one rod
parameters:
  - {name: l, value: 0.5, unit: m, doc: rod length}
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
