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
#define MECHGEN_WRONG_ASSEMBLY 5    /* Newton converged, but in another assembly mode than home's */

/* The name of a status as mechgen's command line prints it: "ok", "outside_workspace",
 * "singular", "not_converged", "non_finite", "wrong_assembly"; "unknown" for any other value. A static string.
 * Defined here (static inline), not in a model's library, so that a program that links the
 * kernels of several models has it once per translation unit and no two definitions clash;
 * FFI that sees only a library calls its <prefix>_<model>_status_string instead. */
static inline const char* mechgen_status_string(int status) {
  switch (status) {
    case MECHGEN_OK: return "ok";
    case MECHGEN_OUTSIDE_WORKSPACE: return "outside_workspace";
    case MECHGEN_SINGULAR: return "singular";
    case MECHGEN_NOT_CONVERGED: return "not_converged";
    case MECHGEN_NON_FINITE: return "non_finite";
    case MECHGEN_WRONG_ASSEMBLY: return "wrong_assembly";
    default: return "unknown";
  }
}

#endif /* MECHGEN_STATUS_H */
