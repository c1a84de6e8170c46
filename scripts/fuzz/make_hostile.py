#!/usr/bin/env python3
"""Writes tests/models/hostile/: one small model per hostile input, each the slider model
(tests/models/slider.yaml) with one thing changed. The first line of each file is
`# expect: error LINE:COL <substring>` or `# expect: accepted`; LINE:COL are filled in from
EXPECT below (checked by hand against the file) and tests/models/hostile/run.py asserts them.

Usage: scripts/fuzz/make_hostile.py   (rewrites the generated files; hand-written ones stay)
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "..", "tests", "models", "hostile")

BASE = """name: slider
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
"""

cases = {}


def case(name, text):
    cases[name] = text


def point_z(expr):
    return BASE.replace("  P: [x, 0, 0]", '  P: [x, 0, "%s"]' % expr)


def gravity_z(expr):
    return BASE.replace("gravity: [0, 0, -g]", 'gravity: [0, 0, "%s"]' % expr)


for f in ["sin", "cos", "tan", "asin", "sqrt", "exp", "log", "abs", "atan2", "sinh", "tgamma", "zeta"]:
    case("call_no_arguments_%s" % f, point_z("%s()" % f))
case("nested_parentheses_10000", point_z("(" * 10000 + "x" + ")" * 10000))
case("nested_parentheses_33", point_z("(" * 33 + "x" + ")" * 33))
case("leading_minus_20000", point_z("-" * 20000 + "x"))
case("leading_minus_4", point_z("----x"))
case("value_50000_digits", BASE.replace("value: 0.5,", "value: " + "1" * 50000 + ","))
case("name_50000_characters", BASE.replace("name: l,", "name: " + "l" * 50000 + ",").replace("length: l", "length: " + "l" * 50000))
case("unknown_symbol_30000", point_z("y" * 30000))
case("unknown_symbol_65", point_z("y" * 65))
case("power_2_100000000", point_z("2^100000000"))
case("power_tower_10_10_10", point_z("10^(10^10)"))
case("power_chain", point_z("x^2^3"))
case("value_1e-100000000", BASE.replace("value: 0.5,", "value: 1e-100000000,"))
case("value_1e400", BASE.replace("value: 0.5,", "value: 1e400,"))
case("value_1e99999999999999999999", BASE.replace("value: 0.5,", "value: 1e99999999999999999999,"))
case("value_1e-400", BASE.replace("value: 0.5,", "value: 1e-400,"))
case("home_1e400", BASE.replace("home: 0.4", "home: 1e400"))
case("expression_1e400", gravity_z("-g*1e400"))
params = "".join("  - {name: p%d, value: 1}\n" % i for i in range(1001))
case("parameters_1001", BASE.replace("parameters:\n", "parameters:\n" + params))
chain = "definitions:\n  d1: \"(x+q)*(x-q)\"\n" + "".join(
    "  d%d: \"(d%d+x)*(d%d-q)\"\n" % (i, i - 1, i - 1) for i in range(2, 13))
case("definition_chain_12", BASE.replace("points:\n", chain + "points:\n"))
chain6 = "definitions:\n  d1: \"(x+q)*(x-q)\"\n" + "".join(
    "  d%d: \"(d%d+x)*(d%d-q)\"\n" % (i, i - 1, i - 1) for i in range(2, 7))
case("definition_chain_6_used", BASE.replace("points:\n", chain6 + "points:\n").replace("P: [x, 0, 0]", 'P: [x, 0, "d6/1000"]'))
case("accepted_definition_chain_5_used", BASE.replace("points:\n", "\n".join(chain6.split("\n")[:6]) + "\npoints:\n")
     .replace("P: [x, 0, 0]", 'P: [x, 0, "d5/1000"]'))
case("power_signed_exponent", point_z("q^-2 + x"))
case("power_of_power_degree", point_z("(x^8)^8"))
case("max_iterations_1e30", BASE + "forward_kinematics:\n  max_iterations: 1e30\n")
case("max_iterations_0.5", BASE + "forward_kinematics:\n  max_iterations: 0.5\n")
case("max_iterations_0", BASE + "forward_kinematics:\n  max_iterations: 0\n")
case("tolerance_2", BASE + "forward_kinematics:\n  tolerance: 2\n")
case("function_sinh", point_z("sinh(q)"))
case("function_pow", point_z("pow(q, 2)"))
case("function_atan2_one_argument", point_z("atan2(q)"))
case("exp_log_q", point_z("exp(log(q))"))
case("sqrt_minus_1", point_z("sqrt(-1)*q"))
case("log_minus_1", point_z("log(-1)"))
case("acos_2", point_z("acos(2)"))
case("division_by_zero", point_z("q/0"))
case("model_name_300", BASE.replace("name: slider\n", "name: " + "s" * 300 + "\n", 1))
for name in ["and", "or", "not", "nullptr", "constexpr", "NAN", "INFINITY", "_Bool", "M_PI",
             "DBL_MAX", "errno", "assert", "x__y", "mechgen_x", "MechGen", "delta", "status",
             "estimate", "t3", "k12", "system0", "pivot1_ok", "lambda1", "fk_x", "std", "I",
             "restrict", "sqrt", "fabs"]:
    case("coordinate_named_%s" % name,
         BASE.replace("{name: x,", "{name: %s," % name).replace("P: [x, 0, 0]", "P: [%s, 0, 0]" % name))
case("coordinate_rate_clash", BASE.replace("{name: m, value: 2", "{name: q_d, value: 2").replace("mass: m}", "mass: q_d}"))
for name in ["int", "class", "std", "status", "params", "inverse_kinematics", "closure", "mechgen"]:
    case("model_named_%s" % name, BASE.replace("name: slider\n", "name: %s\n" % name, 1))
case("duplicate_top_level_key", BASE + "parameters:\n  - {name: k, value: 1}\n")
case("duplicate_key_in_flow", BASE.replace("{name: l, value: 0.5,", "{name: l, value: 0.5, value: 7,"))
case("second_document_invalid", BASE + "---\n[unclosed\n")
case("second_document", BASE + "---\nname: other\n")
case("point_name_sequence", BASE.replace("  A: [0, 0, q]\n", "  A: [0, 0, q]\n  ? [A, B]\n  : [0, 0, 0]\n"))
case("point_name_empty", BASE.replace("  A: [0, 0, q]\n", '  A: [0, 0, q]\n  "": [0, 0, 0]\n'))
case("unexpected_character", point_z("x # 1"))
case("implicit_product", point_z("2 x"))
case("unbalanced_close", point_z("x)"))
case("empty_expression", point_z(" "))
aliases = "x0: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
    "x%d: &%s [*%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s]\n" % ((i, chr(98 + i - 1)) + (chr(97 + i - 1),) * 10)
    for i in range(1, 8))
case("billion_laughs", "description_extra_do_not_use: 0\n" + aliases + BASE)
case("yaml_deep_nesting", BASE.replace("gravity: [0, 0, -g]", "gravity: " + "[" * 5000 + "]" * 5000))
case("control_character", point_z("x\\u0001"))
# accepted: the functions of the table, pi, powers and names next to the reserved ones
case("accepted_functions", point_z("0*(abs(q) + atan2(q, l) + sin(q)^2 + cos(pi/4) + exp(-q^2) + log(l) + sqrt(l) + tan(q/4) + acos(l) + asin(l) + atan(q))"))
case("accepted_names", BASE.replace("{name: x,", "{name: and_,").replace("P: [x, 0, 0]", "P: [and_, 0, 0]")
     .replace("{name: m, value: 2", "{name: Delta, value: 2").replace("mass: m}", "mass: Delta}"))
case("accepted_exponents", point_z("0*(q^(1/2) + q^(-2) + (q^2)^3 + q^32 + 2^(-3))"))
# accepted: a domain check (asin) whose argument is divided by a parameter: the emitted flag of
# that division is named after the divisor, p.l (once an invalid C++ name)
case("accepted_domain_over_parameter", BASE.replace("gravity: [0, 0, -g]\n", "gravity: [0, 0, -g]\n"
     "forward_kinematics:\n  initial_guess: {x: \"sqrt(l^2 - q^2) + asin(q/l)/1000\"}\n"))

if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    for name, text in sorted(cases.items()):
        path = os.path.join(OUT, name + ".yaml")
        first = "# expect: accepted\n" if name.startswith("accepted") else "# expect: error 0:0 ?\n"
        if os.path.exists(path):
            with open(path) as f:
                first = f.readline()
        with open(path, "w") as f:
            f.write(first + text)
    print(len(cases), "files in", os.path.normpath(OUT))
