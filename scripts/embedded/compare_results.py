#!/usr/bin/env python3
"""Compares the QEMU image's results with the host's double results.

Inputs: the host program's host_results.txt (K/I/X/R lines, see tests/embedded/host/) and the
target's semihosting output (target/runner.c), plus the tolerance config
(tests/embedded/tolerances.cfg, format documented there). Checks, per model, kernel and row:

  * the target ran to its END line and reported no harness error (E lines, faults);
  * host and target agree on the models, kernels, input/output counts and row counts;
  * target double: same status as the host, outputs bit-identical or within double_rel/double_abs;
  * target float: same status as the host double, outputs within float_abs + float_rel*|host|;
  * with status 0 (ok), every output is written and finite, on host and target alike.

Every failure names model, kernel, scalar, row, output and the row's inputs. Prints a per-kernel
summary of the observed errors (to set tolerances), and exits 1 on any failure.

usage: compare_results.py --expected host_results.txt --target qemu_output.txt
                          --tolerances tests/embedded/tolerances.cfg [--max-report N]
"""

import argparse
import math
import struct
import sys
from collections import OrderedDict

POISON_D = 0x7FF40000DEADBEEF  # target/runner.c and host: output never written
POISON_F = 0x7FA0BEEF


def bits_to_double(h):
    return struct.unpack("<d", struct.pack("<Q", int(h, 16)))[0]


def bits_to_float(h):
    return struct.unpack("<f", struct.pack("<I", int(h, 16)))[0]


class Tolerances:
    def __init__(self, path):
        self.rules = []
        with open(path) as f:
            for lineno, line in enumerate(f, 1):
                line = line.split("#", 1)[0].strip()
                if not line:
                    continue
                p = line.split()
                if not 4 <= len(p) <= 6:
                    raise SystemExit("%s:%d: expected <model> <kernel> <float_rel> <float_abs> "
                                     "[<double_rel> [<double_abs>]]" % (path, lineno))
                try:
                    vals = [float(x) for x in p[2:]]
                except ValueError:
                    raise SystemExit("%s:%d: tolerances must be numbers" % (path, lineno))
                if any(v < 0 or not math.isfinite(v) for v in vals):
                    raise SystemExit("%s:%d: tolerances must be finite and >= 0" % (path, lineno))
                vals += [1e-12, 0.0][len(vals) - 2:]
                self.rules.append((p[0], p[1], vals[:4], "%s:%d" % (path, lineno)))
        if not any(r[0] == "*" and r[1] == "*" for r in self.rules):
            self.rules.append(("*", "*", [1e-4, 1e-6, 1e-12, 0.0], "built-in default"))

    def lookup(self, model, kernel):
        best, rank = None, -1
        for m, k, vals, where in self.rules:
            if m not in ("*", model) or k not in ("*", kernel):
                continue
            r = (m != "*") * 2 + (k != "*")
            if r >= rank:  # a later line of the same specificity overrides an earlier one
                best, rank = (vals, where), r
        return best


def parse_lines(path, allowed):
    recs = []
    with open(path, errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            if line[:2] in allowed or line.startswith("MECHGEN_EMBEDDED"):
                recs.append(line.split())
    return recs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--expected", required=True)
    ap.add_argument("--target", required=True)
    ap.add_argument("--tolerances", required=True)
    ap.add_argument("--max-report", type=int, default=10, help="failures shown per kernel and scalar")
    args = ap.parse_args()

    tol = Tolerances(args.tolerances)
    failures = []

    # ---- host side -------------------------------------------------------------------------
    kernels = OrderedDict()  # (model, kernel) -> dict
    host = {}
    for r in parse_lines(args.expected, ("K ", "I ", "X ", "R ")):
        if r[0] == "K":
            kernels[(r[1], r[2])] = {"n_in": int(r[3].split("=")[1]), "n_out": int(r[4].split("=")[1]),
                                     "rows": int(r[5].split("=")[1]), "names": [], "inputs": {}}
        elif r[0] == "I":
            kernels[(r[1], r[2])]["names"] = r[3:]
        elif r[0] == "X":
            kernels[(r[1], r[2])]["inputs"][int(r[3])] = r[4:]
        elif r[0] == "R":
            host[(r[1], r[2], int(r[4]))] = (int(r[5]), r[6:])

    # ---- target side -----------------------------------------------------------------------
    target, tkernels, stack = {}, OrderedDict(), {}
    began = ended = False
    with open(args.target, errors="replace") as f:
        raw = f.read().splitlines()
    for line in raw:
        p = line.split()
        if not p:
            continue
        if line.startswith("MECHGEN_EMBEDDED BEGIN"):
            began = True
        elif line.startswith("MECHGEN_EMBEDDED END"):
            ended = True
            if "errors=0" not in line:
                failures.append("target: harness reported errors: " + line)
        elif line.startswith("MECHGEN_EMBEDDED FAULT"):
            failures.append("target: CPU fault (see the register dump in the QEMU output)")
        elif p[0] == "E":
            failures.append("target: harness error: " + line[2:])
        elif p[0] == "K" and len(p) == 6:
            tkernels[(p[1], p[2])] = (int(p[3].split("=")[1]), int(p[4].split("=")[1]), int(p[5].split("=")[1]))
        elif p[0] == "R" and len(p) >= 6:
            target[(p[1], p[2], p[3], int(p[4]))] = (int(p[5]), p[6:])
        elif p[0] == "S" and len(p) == 5:
            stack[(p[1], p[2], p[3])] = int(p[4].split("=")[1])
    if not began:
        failures.append("target: no 'MECHGEN_EMBEDDED BEGIN' line: the image did not start or print "
                        "(last output line: %r)" % (raw[-1] if raw else ""))
    elif not ended:
        last_k = next((l for l in reversed(raw) if l.startswith("K ")), None)
        failures.append("target: output ends before 'MECHGEN_EMBEDDED END' (crash, hang or timeout) %s; "
                        "last line: %r" % ("in or after kernel %s" % "/".join(last_k.split()[1:3]) if last_k
                                           else "before the first kernel", raw[-1] if raw else ""))

    for key in kernels:
        if key not in tkernels:
            failures.append("%s/%s: kernel known to the host but not run by the target" % key)
    for key in tkernels:
        if key not in kernels:
            failures.append("%s/%s: kernel run by the target but unknown to the host" % key)
        else:
            h = kernels[key]
            if tkernels[key] != (h["n_in"], h["n_out"], h["rows"]):
                failures.append("%s/%s: target has n_in/n_out/rows %s, host %s" % (
                    key + (tkernels[key], (h["n_in"], h["n_out"], h["rows"]))))

    # ---- per-row comparison ----------------------------------------------------------------
    summary = []
    for (model, kernel), info in kernels.items():
        (f_rel, f_abs, d_rel, d_abs), where = tol.lookup(model, kernel)
        names = info["names"] or ["in%d" % i for i in range(info["n_in"])]
        st = {"rows": info["rows"], "ok": 0, "d_same": 0, "d_rel": 0.0, "f_abs": 0.0, "f_rel": 0.0, "f_ratio": 0.0}
        shown = {"d": 0, "f": 0}
        nfail = {"d": 0, "f": 0}

        def fail(scalar, row, msg):
            nfail[scalar] += 1
            if shown[scalar] < args.max_report:
                shown[scalar] += 1
                ins = info["inputs"].get(row, [])
                failures.append("%s/%s %s row %d: %s\n      inputs: %s" % (
                    model, kernel, "double" if scalar == "d" else "float", row, msg,
                    " ".join("%s=%s" % (n, v) for n, v in zip(names, ins))))

        started = (model, kernel) in tkernels
        for row in range(info["rows"] if started else 0):
            if (model, kernel, row) not in host:
                failures.append("%s/%s row %d: no host result" % (model, kernel, row))
                continue
            hstatus, hbits = host[(model, kernel, row)]
            hvals = [bits_to_double(b) for b in hbits]
            if hstatus == 0:
                st["ok"] += 1
                for i, (b, v) in enumerate(zip(hbits, hvals)):
                    if int(b, 16) == POISON_D:
                        fail("d", row, "out[%d] not written by the host double kernel (status ok)" % i)
                    elif not math.isfinite(v):
                        fail("d", row, "out[%d] = %r from the host double kernel with status ok" % (i, v))
            for scalar in ("d", "f"):
                t = target.get((model, kernel, scalar, row))
                if t is None:
                    fail(scalar, row, "no target result")
                    continue
                tstatus, tbits = t
                if tstatus != hstatus:
                    fail(scalar, row, "status %d on the target, %d on the host (double)" % (tstatus, hstatus))
                    continue
                if len(tbits) != len(hbits):
                    fail(scalar, row, "%d outputs on the target, %d on the host" % (len(tbits), len(hbits)))
                    continue
                if hstatus != 0:
                    continue  # outputs are unspecified unless ok
                for i, (tb, hv) in enumerate(zip(tbits, hvals)):
                    if scalar == "d":
                        tv = bits_to_double(tb)
                        if int(tb, 16) == POISON_D:
                            fail("d", row, "out[%d] not written (status ok)" % i)
                            continue
                        if not math.isfinite(tv):
                            fail("d", row, "out[%d] = %r with status ok" % (i, tv))
                            continue
                        if tb == hbits[i]:
                            st["d_same"] += 1
                            continue
                        diff = abs(tv - hv)
                        scale = max(abs(tv), abs(hv))
                        rel = diff / scale if scale > 0 else 0.0
                        st["d_rel"] = max(st["d_rel"], rel)
                        if not diff <= d_abs + d_rel * scale:
                            fail("d", row, "out[%d]: target %.17g (0x%s) vs host %.17g (0x%s): relative "
                                 "difference %.3g > %g (%s)" % (i, tv, tb, hv, hbits[i], rel, d_rel, where))
                    else:
                        tv = bits_to_float(tb)
                        if int(tb, 16) == POISON_F:
                            fail("f", row, "out[%d] not written (status ok)" % i)
                            continue
                        if not math.isfinite(tv):
                            fail("f", row, "out[%d] = %r with status ok" % (i, tv))
                            continue
                        diff = abs(tv - hv)
                        bound = f_abs + f_rel * abs(hv)
                        st["f_abs"] = max(st["f_abs"], diff)
                        if hv != 0:
                            st["f_rel"] = max(st["f_rel"], diff / abs(hv))
                        if bound > 0:
                            st["f_ratio"] = max(st["f_ratio"], diff / bound)
                        elif diff > 0:
                            st["f_ratio"] = math.inf
                        if not diff <= bound:
                            fail("f", row, "out[%d]: target float %.9g vs host double %.17g: |diff| %.3g > "
                                 "bound %.3g (float_rel %g, float_abs %g from %s)" % (
                                     i, tv, hv, diff, bound, f_rel, f_abs, where))
        for scalar in ("d", "f"):
            if nfail[scalar] > shown[scalar]:
                failures.append("%s/%s %s: %d more failures not shown" % (
                    model, kernel, "double" if scalar == "d" else "float", nfail[scalar] - shown[scalar]))
        summary.append((model, kernel, st, stack.get((model, kernel, "d")), stack.get((model, kernel, "f")),
                        nfail["d"] + nfail["f"]))

    # ---- report ----------------------------------------------------------------------------
    print("%-20s %-24s %5s %5s %10s %11s %11s %11s %10s %8s %8s" % (
        "model", "kernel", "rows", "ok", "d_bitsame", "d_max_rel", "f_max_abs", "f_max_rel", "f_err/tol",
        "stack_d", "stack_f"))
    for model, kernel, st, sd, sf, nf in summary:
        n_out = kernels[(model, kernel)]["n_out"]
        print("%-20s %-24s %5d %5d %10s %11.3g %11.3g %11.3g %10.3g %8s %8s%s" % (
            model, kernel, st["rows"], st["ok"], "%d/%d" % (st["d_same"], st["ok"] * n_out), st["d_rel"],
            st["f_abs"], st["f_rel"], st["f_ratio"], sd if sd is not None else "-",
            sf if sf is not None else "-", "   FAIL" if nf else ""))
    not_run = [k for k, v in kernels.items() if v["rows"] == 0]
    if not_run:
        print("not run (no input states): " + ", ".join("%s/%s" % k for k in not_run))
    for f in failures:
        print("FAIL " + f)
    n_rows = sum(v["rows"] for v in kernels.values())
    bad_kernels = sum(1 for s in summary if s[5])
    prefixes = tuple("%s/%s " % k for k in kernels) + tuple("%s/%s:" % k for k in kernels)
    other = sum(1 for f in failures if not f.startswith(prefixes))
    print("embedded compare: %d kernels, %d rows x {double,float}; %d passed, %d failed%s" % (
        len(kernels), n_rows, len(summary) - bad_kernels, bad_kernels,
        "; %d other failures" % other if other else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
