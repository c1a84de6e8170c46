#!/usr/bin/env python3
"""Energy drift and order of mechgen simulate's integrators, free motion of both models.

For each model (the free motions the test suite simulates, see docs/simulation.md), each
integrator and each step h, runs `mechgen simulate --free --duration 1` and prints:

  drift    max |E(t) − E(0)| over the run, relative to the peak kinetic energy max T(t)
           (the energy that moves: E itself depends on the datum of U)
  closure  the largest closure residual max |Γ| written
  error    max |q(1 s) − q_ref(1 s)| + |q̇(1 s) − q̇_ref(1 s)| over the actuated coordinates,
           against RK4 at h_min / 4
  order    log(e₁/e₂) / log(h₁/h₂) of successive steps, for the errors and for the drifts

Usage: scripts/simulate/convergence.py [--mechgen build/generator/mechgen] [--steps 1e-3,5e-4,...]
"""
import argparse
import csv
import io
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# The free motions (Q = 0) of docs/simulation.md: the delta's carriages thrown upward (unequal
# rates, so that the platform swings sideways and back), CaPaMan swinging about its stable pose.
CASES = {
    "prismatic_delta": ["--set-initial", "q1_d=5.005", "--set-initial", "q2_d=4.905", "--set-initial", "q3_d=4.805"],
    "capaman": ["--set-initial", "alpha1=-1.0471975511965976", "--set-initial", "alpha2=-1.2217304763960306",
                "--set-initial", "alpha3=-0.8726646259971648"],
}


def simulate(mechgen, model, integrator, h, extra):
    command = [mechgen, "simulate", os.path.join(ROOT, "models", model + ".yaml"), "--free", "--duration", "1",
               "--dt", repr(h), "--integrator", integrator] + extra
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


def summary(rows, actuated):
    e0 = float(rows[0]["E"])
    peak_t = max(float(r["T"]) for r in rows)
    drift = max(abs(float(r["E"]) - e0) for r in rows) / peak_t
    closure = max(float(r["closure"]) for r in rows)
    end = rows[-1]
    final = [float(end[name]) for name in actuated] + [float(end[name + "_d"]) for name in actuated]
    assert all(r["status"] == "ok" for r in rows)
    return drift, closure, final, peak_t


def order(previous, current, h_previous, h):
    """The observed order log(e_previous / e) / log(h_previous / h)."""
    if previous is None or current <= 0 or previous <= 0:
        return ""
    return "%.2f" % (math.log(previous / current) / math.log(h_previous / h))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mechgen", default=os.path.join(ROOT, "build", "generator", "mechgen"))
    parser.add_argument("--steps", default="1e-2,5e-3,2.5e-3,1e-3,5e-4,2.5e-4,1e-4")
    args = parser.parse_args()
    steps = [float(s) for s in args.steps.split(",")]
    for model, extra in CASES.items():
        reference_rows = simulate(args.mechgen, model, "rk4", min(steps) / 4, extra)
        header = list(reference_rows[0].keys())
        # columns: time, q (n), x (m), q_d (n), x_d (m), Q (n), T, …: 3n + 2m before T, n + m before q1_d
        n = (header.index("T") - 1) - 2 * (header.index(header[1] + "_d") - 1)
        actuated = header[1 : 1 + n]
        _, _, reference, _ = summary(reference_rows, actuated)
        print("\n%s (reference: RK4 at h = %g s)\n" % (model, min(steps) / 4))
        print("| integrator | h [s] | energy drift / max T | order | closure max abs(Gamma) | error at 1 s | order |")
        print("|---|---|---|---|---|---|---|")
        for integrator in ("rk4", "semi_implicit_euler"):
            previous_drift = previous_error = previous_h = None
            for h in steps:
                drift, closure, final, peak_t = summary(simulate(args.mechgen, model, integrator, h, extra), actuated)
                error = max(abs(a - b) for a, b in zip(final, reference))
                print("| %s | %g | %.2e | %s | %.1e | %.2e | %s |" % (integrator, h, drift, order(previous_drift, drift, previous_h, h),
                                                                 closure, error, order(previous_error, error, previous_h, h)))
                previous_drift, previous_error, previous_h = drift, error, h
        print("\n(max T = %.6g J)" % peak_t)
    return 0


if __name__ == "__main__":
    sys.exit(main())
