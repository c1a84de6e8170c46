/* The SymPy peer's kernels (prismatic_delta_sympy.c, written by prismatic_delta_sympy.py):
 * param in the model's order (s_B s_P l PQ m_cart m_link m_plat g), in/out as the emitted
 * kernels' (prismatic_delta/inverse_kinematics.hpp, inverse_dynamics_task.hpp). They check
 * nothing: an unreachable pose writes NaN. */
#ifndef PRISMATIC_DELTA_SYMPY_H
#define PRISMATIC_DELTA_SYMPY_H

#ifdef __cplusplus
extern "C" {
#endif

/* x y z -> q1 q2 q3 */
void sympy_prismatic_delta_inverse_kinematics(const double* param, const double* in, double* out);
/* x y z, x_d y_d z_d, x_dd y_dd z_dd -> Q1 Q2 Q3 lambda1 lambda2 lambda3 */
void sympy_prismatic_delta_inverse_dynamics_task(const double* param, const double* in, double* out);

#ifdef __cplusplus
}
#endif

#endif
