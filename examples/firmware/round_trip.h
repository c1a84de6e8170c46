/* The forward kinematics of the C++ kernels (header-only templates, float), called from C. */
#ifndef ROUND_TRIP_H
#define ROUND_TRIP_H

#ifdef __cplusplus
extern "C" {
#endif

/* The largest |pose − forward_kinematics(carts)| component (m), or 1 when it fails. */
float round_trip_error(const float pose[3], const float carts[3]);

#ifdef __cplusplus
}
#endif

#endif
