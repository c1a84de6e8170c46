#!/usr/bin/python3
"""The SymPy peer of the benchmark: the prismatic delta's inverse kinematics and task-space
inverse dynamics derived the way an engineer would with SymPy (Debian's python3-sympy), reduced
by `cse` and printed as C99 — the tool mechgen is compared with. Writes
bench/sympy/prismatic_delta_sympy.c (committed; `--check FILE` compares instead of writing).

Written from the mechanics, not from mechgen: cart i slides on the vertical rail above base
corner B_i, its rod of length l reaches the platform joint P_i; with d_i = P_i - A_i,
|d_i|^2 = l^2 gives q_i = z + sqrt(l^2 - dx_i^2 - dy_i^2) (carts above the platform).
q_dot and q_ddot by the velocity and acceleration closures (J_q diagonal). The platform (lumped mass M_p = m_plat + 3 m_link)
is held by the three rod forces 2 lambda_i d_i: J_x^T lambda = (M_p / 2)(x_dd + g z_hat), J_x
with rows d_i; each cart (m_c = m_cart + m_link) needs Q_i = m_c (q_dd_i + g) + 2 lambda_i d_iz.
SymPy's output checks nothing: an unreachable pose gives NaN, as a user's SymPy kernel would.
"""
import sys

import sympy as sp

PARAMS = sp.symbols("s_B s_P l PQ m_cart m_link m_plat g")  # the model's parameter order


def derive():
    s_B, s_P, l, PQ, m_cart, m_link, m_plat, g = PARAMS
    X = sp.Matrix(sp.symbols("x y z"))
    Xd = sp.Matrix(sp.symbols("x_d y_d z_d"))
    Xdd = sp.Matrix(sp.symbols("x_dd y_dd z_dd"))
    h = sp.sqrt(3) / 6  # inradius of the unit equilateral triangle
    corners = [(-sp.Rational(1, 2), -h), (sp.Rational(1, 2), -h), (0, 2 * h)]
    q, d = [], []
    for cx, cy in corners:
        dx = X[0] + cx * s_P - cx * s_B  # P_i - A_i, horizontal part
        dy = X[1] + cy * s_P - cy * s_B
        qi = X[2] + sp.sqrt(l**2 - dx**2 - dy**2)
        q.append(qi)
        d.append([dx, dy, X[2] - qi])
    # J_x xd = J_q qd with J_x rows d_i and J_q = diag(z - q_i); differentiating |d_i|^2 = l^2
    # twice: d_i . xdd + |d_i_dot|^2 = (z - q_i) qdd_i (the paper's eqs. 7 and 8, sign checked).
    Jx = sp.Matrix(d)
    qd = [(Jx[i, :] * Xd)[0] / d[i][2] for i in range(3)]
    w = [Xd[0]**2 + Xd[1]**2 + (Xd[2] - qd[i])**2 for i in range(3)]
    qdd = [((Jx[i, :] * Xdd)[0] + w[i]) / d[i][2] for i in range(3)]
    M_p = m_plat + 3 * m_link
    m_c = m_cart + m_link
    f = M_p / 2 * (Xdd + sp.Matrix([0, 0, g]))
    lam = Jx.T.adjugate() * f / Jx.det()  # J_x^T lambda = f
    Q = [m_c * (qdd[i] + g) + 2 * lam[i] * d[i][2] for i in range(3)]
    return {
        "inverse_kinematics": (list(X), q),
        "inverse_dynamics_task": (list(X) + list(Xd) + list(Xdd), Q + list(lam)),
    }


def c_function(name, inputs, outputs):
    """One C99 function: the parameters and inputs unpacked, cse's intermediates, the outputs."""
    replacements, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("t"))
    lines = ["void sympy_prismatic_delta_%s(const double* param, const double* in, double* out) {" % name]
    lines += ["  const double %s = param[%d];" % (p, i) for i, p in enumerate(PARAMS)
              if any(e.has(p) for e in outputs)]
    lines += ["  const double %s = in[%d];" % (v, i) for i, v in enumerate(inputs)
              if any(e.has(v) for e in outputs)]
    lines += ["  const double %s = %s;" % (t, sp.ccode(e, standard="C99")) for t, e in replacements]
    lines += ["  out[%d] = %s;" % (i, sp.ccode(e, standard="C99")) for i, e in enumerate(reduced)]
    return "\n".join(lines) + "\n}\n"


def render():
    parts = ["/* The prismatic delta's inverse kinematics and task-space inverse dynamics by SymPy %s:\n"
             " * cse + C99 printer. Written by bench/sympy/prismatic_delta_sympy.py; do not edit.\n"
             " * param: s_B s_P l PQ m_cart m_link m_plat g; in/out as the emitted kernels'. */\n"
             "#include <math.h>\n\n#include \"prismatic_delta_sympy.h\"\n" % sp.__version__]
    for name, (inputs, outputs) in derive().items():
        parts.append("\n" + c_function(name, inputs, outputs))
    return "".join(parts)


def main(argv):
    text = render()
    if len(argv) == 3 and argv[1] == "--check":
        with open(argv[2]) as f:
            if f.read() != text:
                sys.exit("%s is not what %s writes: run it" % (argv[2], argv[0]))
        return
    if len(argv) != 1:
        sys.exit("usage: prismatic_delta_sympy.py [--check FILE]")
    out = __file__.replace(".py", ".c")
    with open(out, "w") as f:
        f.write(text)
    print("wrote " + out)


if __name__ == "__main__":
    main(sys.argv)
