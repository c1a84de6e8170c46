/* Status codes every mechgen kernel returns (C view; the C++ view is status.hpp).
 * A kernel never reports a problem with NaN: it returns one of these, and its outputs are
 * written only when it returns MECHGEN_OK. */
#ifndef MECHGEN_STATUS_H
#define MECHGEN_STATUS_H

#define MECHGEN_OK 0                /* outputs written */
#define MECHGEN_OUTSIDE_WORKSPACE 1 /* the pose cannot be assembled (a negative square root) */
#define MECHGEN_SINGULAR 2          /* a singularity measure (a divisor) is exactly zero */
#define MECHGEN_NOT_CONVERGED 3     /* Newton's method did not meet its tolerance in time */
#define MECHGEN_NON_FINITE 4        /* an input or a result is infinite or NaN */

#endif /* MECHGEN_STATUS_H */
