/* The prismatic delta's inverse kinematics and task-space inverse dynamics by SymPy 1.11.1:
 * cse + C99 printer. Written by bench/sympy/prismatic_delta_sympy.py; do not edit.
 * param: s_B s_P l PQ m_cart m_link m_plat g; in/out as the emitted kernels'. */
#include <math.h>

#include "prismatic_delta_sympy.h"

void sympy_prismatic_delta_inverse_kinematics(const double* param, const double* in, double* out) {
  const double s_B = param[0];
  const double s_P = param[1];
  const double l = param[2];
  const double x = in[0];
  const double y = in[1];
  const double z = in[2];
  const double t0 = (1.0/2.0)*s_B;
  const double t1 = (1.0/2.0)*s_P;
  const double t2 = sqrt(3);
  const double t3 = (1.0/6.0)*t2;
  const double t4 = -pow(l, 2);
  const double t5 = t4 + pow(s_B*t3 - s_P*t3 + y, 2);
  const double t6 = (1.0/3.0)*t2;
  out[0] = z + sqrt(-t5 - pow(t0 - t1 + x, 2));
  out[1] = z + sqrt(-t5 - pow(-t0 + t1 + x, 2));
  out[2] = z + sqrt(-t4 - pow(x, 2) - pow(-s_B*t6 + s_P*t6 + y, 2));
}

void sympy_prismatic_delta_inverse_dynamics_task(const double* param, const double* in, double* out) {
  const double s_B = param[0];
  const double s_P = param[1];
  const double l = param[2];
  const double m_cart = param[4];
  const double m_link = param[5];
  const double m_plat = param[6];
  const double g = param[7];
  const double x = in[0];
  const double y = in[1];
  const double x_d = in[3];
  const double y_d = in[4];
  const double z_d = in[5];
  const double x_dd = in[6];
  const double y_dd = in[7];
  const double z_dd = in[8];
  const double t0 = m_cart + m_link;
  const double t1 = (1.0/2.0)*s_B;
  const double t2 = (1.0/2.0)*s_P;
  const double t3 = t1 - t2 + x;
  const double t4 = sqrt(3);
  const double t5 = (1.0/6.0)*t4;
  const double t6 = s_B*t5;
  const double t7 = s_P*t5;
  const double t8 = t6 - t7 + y;
  const double t9 = -pow(l, 2);
  const double t10 = pow(t8, 2) + t9;
  const double t11 = sqrt(-t10 - pow(t3, 2));
  const double t12 = 1.0/t11;
  const double t13 = t8*y_d;
  const double t14 = pow(x_d, 2) + pow(y_d, 2);
  const double t15 = t14 + t8*y_dd;
  const double t16 = t4*x;
  const double t17 = t16*t2;
  const double t18 = t1*t16;
  const double t19 = pow(s_B, 2);
  const double t20 = t19*t5;
  const double t21 = pow(s_P, 2);
  const double t22 = t21*t5;
  const double t23 = (1.0/3.0)*t4;
  const double t24 = -s_B*s_P*t23 + t20 + t22;
  const double t25 = -t1*y + t2*y + t24;
  const double t26 = (3.0/2.0)*m_link + (1.0/2.0)*m_plat;
  const double t27 = t26*(g + z_dd);
  const double t28 = s_P*x;
  const double t29 = s_B*x;
  const double t30 = s_B*y;
  const double t31 = t9 + pow(x, 2);
  const double t32 = -2.0/3.0*s_B*s_P + (1.0/3.0)*t19 + (1.0/3.0)*t21 + t31 + pow(y, 2);
  const double t33 = -1.0/3.0*s_P*t4*y + t23*t30 + t32;
  const double t34 = sqrt(-t28 + t29 - t33);
  const double t35 = t34*x;
  const double t36 = s_P*y;
  const double t37 = sqrt((2.0/3.0)*s_B*t4*y - t32 - 2.0/3.0*t36*t4);
  const double t38 = t37*x;
  const double t39 = -1.0/2.0*s_P*t37 + t1*t37;
  const double t40 = t26*y_dd;
  const double t41 = t34*y;
  const double t42 = -t41;
  const double t43 = s_B*t23;
  const double t44 = t37*y;
  const double t45 = t37*t6 - t37*t7 + t44;
  const double t46 = t26*x_dd;
  const double t47 = sqrt(t28 - t29 - t33);
  const double t48 = t47*y;
  const double t49 = t47*x;
  const double t50 = 1.0/((1.0/3.0)*s_B*s_P*t34*t4 + (1.0/3.0)*s_B*s_P*t37*t4 + (1.0/3.0)*s_B*s_P*t4*t47 + (1.0/2.0)*s_B*t34*y + (1.0/2.0)*s_B*t4*t47*x - s_B*t44 + (1.0/2.0)*s_B*t47*y + (1.0/2.0)*s_P*t34*t4*x + s_P*t37*y - t1*t35*t4 - t2*t4*t49 - t2*t41 - t2*t48 - t20*t34 - t20*t37 - t20*t47 - t22*t34 - t22*t37 - t22*t47);
  const double t51 = t50*(t27*(t17 - t18 + t25) + t40*(-t35 + t38 - t39) + t46*((1.0/3.0)*s_P*t34*t4 - t34*t43 - t42 - t45));
  const double t52 = -t1 + t2 + x;
  const double t53 = sqrt(-t10 - pow(t52, 2));
  const double t54 = 1.0/t53;
  const double t55 = -t49;
  const double t56 = s_P*t23;
  const double t57 = t50*(t27*(-t17 + t18 + t25) + t40*(-t38 - t39 - t55) + t46*(t43*t47 + t45 - t47*t56 - t48));
  const double t58 = -t43 + t56 + y;
  const double t59 = sqrt(-t31 - pow(t58, 2));
  const double t60 = 1.0/t59;
  const double t61 = t50*(t27*(t24 + t30 - t36) + t40*(t1*t34 + t1*t47 - t2*t34 - t2*t47 + t35 + t55) + t46*(-t34*t6 + t34*t7 + t42 + t47*t6 - t47*t7 + t48));
  out[0] = t0*(g - t12*(-t11*z_dd + t15 + t3*x_dd + pow(t12*(-t11*z_d + t13 + t3*x_d) + z_d, 2))) - 2*t11*t51;
  out[1] = t0*(g - t54*(t15 + t52*x_dd - t53*z_dd + pow(t54*(t13 + t52*x_d - t53*z_d) + z_d, 2))) - 2*t53*t57;
  out[2] = t0*(g - t60*(t14 + t58*y_dd - t59*z_dd + x*x_dd + pow(t60*(t58*y_d - t59*z_d + x*x_d) + z_d, 2))) - 2*t59*t61;
  out[3] = t51;
  out[4] = t57;
  out[5] = t61;
}
