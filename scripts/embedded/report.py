#!/usr/bin/env python3
"""Writes docs/embedded.md from the runs and sweeps of scripts/embedded/report.sh.

usage: report.py --repo R --out FILE --commands commands.log [--mechgen M]
                 --run NAME=DIR ...          run_embedded_tests.sh build folders (DIR/run.log, DIR/target)
                 --sweep VARIANT:DOMAIN:MODEL=FILE ...   mechgen_float_sweep outputs
                 --delta VARIANT:WHERE=FILE ...          delta print-volume sweeps (WHERE: host|target)

Run names: <variant>[_nme], "_nme" = built with -fno-math-errno. Runs of the variants "params" and
"bake" are measured (sizes, stacks, static and traced cycle estimates); the others are only
reported as passed or failed. Nothing here names a model or a kernel, except the summary of the
issue's done-when numbers (the prismatic delta's float inverse_kinematics and
inverse_dynamics_task) and the delta's Marlin comparison, which exist only when that model does.
"""

import argparse
import datetime  # noqa: F401  (no timestamps are written: the report is reproducible)
import os
import re
import struct
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mechgen_elf as me  # noqa: E402
import mechgen_trace  # noqa: E402
import measure_kernels as mk  # noqa: E402

CLOCK_HZ = 168e6
TYP = {"f": "float", "d": "double"}
VARIANT_TEXT = {
    "params": "Params&lt;T&gt; struct (generated/ as committed)",
    "bake": "`--bake` (parameters as literals)",
    "prefixed": "`--c-prefix acme --namespace acme::kin`",
    "bake_prefixed": "`--bake --c-prefix acme --namespace acme::kin`",
}
# done-when of issue 5, for the prismatic delta's float kernels
LIMITS = {"inverse_kinematics": 1024, "inverse_dynamics_task": 2048}
STACK_LIMIT = 256
MIN_RATE_HZ = 100e3


def tool_version(cmd):
    try:
        out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True).stdout
        return out.splitlines()[0].strip() if out else "?"
    except OSError:
        return "?"


def khz(cycles):
    return CLOCK_HZ / cycles / 1e3 if cycles else float("inf")


# ---- runs ------------------------------------------------------------------------------------------

class Run:
    def __init__(self, name, path):
        self.name = name
        self.path = path
        self.variant = name[:-4] if name.endswith("_nme") else name
        self.no_errno = name.endswith("_nme")
        self.log = ""
        p = os.path.join(path, "run.log")
        if os.path.exists(p):
            with open(p, errors="replace") as f:
                self.log = f.read()
        self.passed = "embedded: 1 passed, 0 failed" in self.log
        self.man = None
        self.data = None
        mpath = os.path.join(path, "target", "embedded_manifest.json")
        if os.path.exists(mpath):
            self.man = me.load_manifest(os.path.join(path, "target"))

    def measure(self):
        if self.man is None:
            return
        trace = mechgen_trace.trace_cycles(self.man)
        self.data = mk.collect(self.man, os.path.join(self.path, "qemu_output.txt"), None, trace)

    def row(self, model, kernel, scalar, functions=False):
        for r in (self.data or {}).get("functions" if functions else "rows", []):
            if r["model"] == model and r["kernel"] == kernel and r["scalar"] == scalar and not r.get("missing"):
                return r
        return None

    def summary_lines(self):
        """The log's verdict lines: step results, symbol checks, comparison summary."""
        keep = []
        for line in self.log.splitlines():
            if re.match(r"^(FAIL|ok   symbols|warning symbols|symbols:|embedded: \d|compare|target vs host|ok:)", line) \
                    or "passed" in line and "compare" in line:
                keep.append(line.strip())
        return keep


def trace_max(r):
    t = r.get("trace") if r else None
    return max(c for c, _ in t) if t else None


def trace_mean(r):
    t = r.get("trace") if r else None
    return sum(c for c, _ in t) / len(t) if t else None


def insns_max(r):
    t = r.get("trace") if r else None
    return max(n for _, n in t) if t else None


def cycles_for_rate(r):
    """The cycle count the call rate is computed from: the traced worst case when there is one."""
    t = trace_max(r)
    return t if t is not None else r["cycles_est"]


def fmt_rate(cycles):
    return "%.0f" % khz(cycles) if cycles else "-"


def stack_text(r):
    s = "%d" % r["stack_max"]
    if r.get("stack_notes"):
        s += " (%s)" % ", ".join(r["stack_notes"])
    return s


# ---- units of the sweeps ---------------------------------------------------------------------------

SCALE = {"m": (1e6, "µm"), "m/s": (1e6, "µm/s"), "m/s^2": (1e6, "µm/s²"), "rad": (1e6, "µrad"),
         "rad/s": (1e6, "µrad/s"), "rad/s^2": (1e6, "µrad/s²"), "N": (1.0, "N"), "N·m": (1.0, "N·m"),
         "N m": (1.0, "N·m"), "J": (1.0, "J"), "W": (1.0, "W")}


def actuated_units(model_file):
    """Units of the actuated coordinates, in order, from the model file (None if unreadable)."""
    try:
        import yaml  # python3-yaml; optional
        with open(model_file) as f:
            model = yaml.safe_load(f)
        return [c.get("unit") for c in model["coordinates"]["actuated"]]
    except Exception:  # noqa: BLE001 - any failure: fall back to the headers
        return None


def output_units(generated_dir, model):
    """{kernel: {output: unit}} from the '/// out:' lines of the C++ headers, plus generalized forces
    Q<i> from the unit of the i-th actuated coordinate (the outputs of inverse_kinematics)."""
    units = {}
    d = os.path.join(generated_dir, model)
    for fn in sorted(os.listdir(d)) if os.path.isdir(d) else []:
        if not fn.endswith(".hpp"):
            continue
        with open(os.path.join(d, fn), errors="replace") as f:
            text = f.read()
        k = fn[:-4]
        m = re.search(r"^/// out: (.*?)(?: \(written only|$)", text, re.M)
        if not m:
            continue
        per = {}
        for item in m.group(1).split(", "):
            mm = re.match(r"^(\w+)(?: \[([^\]]+)\])?", item.strip())
            if mm:
                per[mm.group(1)] = mm.group(2)
        units[k] = per
    actuated = actuated_units(os.path.join(os.path.dirname(generated_dir), "models", model + ".yaml"))
    if actuated is None:
        actuated = list(units.get("inverse_kinematics", {}).values())  # its outputs, in order
    force = {"m": "N", "rad": "N·m"}
    for k, per in units.items():
        for name in per:
            mq = re.match(r"^Q(\d+)$", name)
            if per[name] is None and mq and int(mq.group(1)) <= len(actuated):
                per[name] = force.get(actuated[int(mq.group(1)) - 1])
    return units


def group_outputs(rows, units):
    """Rows of one sweep grouped by kernel and unit, in order."""
    groups = []
    for r in rows:
        unit = units.get(r["kernel"], {}).get(r["output"])
        if groups and groups[-1]["kernel"] == r["kernel"] and groups[-1]["unit"] == unit:
            g = groups[-1]
        else:
            g = {"kernel": r["kernel"], "unit": unit, "outputs": [], "max": 0.0, "sum2": 0.0, "ref": 0.0,
                 "n": r["n"], "mismatch": r["mismatch"]}
            groups.append(g)
        g["outputs"].append(r["output"])
        g["max"] = max(g["max"], r["max"])
        g["sum2"] += r["rms"] ** 2
        g["ref"] = max(g["ref"], r["ref"])
    for g in groups:
        g["rms"] = (g["sum2"] / len(g["outputs"])) ** 0.5
    return groups


def names_text(names):
    """q1, q2, q3 -> q1..q3; Gamma_dep_1_1 .. Gamma_dep_9_9 -> Gamma_dep_1_1..Gamma_dep_9_9 (81)."""
    if len(names) <= 3:
        return ", ".join(names)
    return "%s..%s (%d)" % (names[0], names[-1], len(names))


def read_sweep(path):
    head, rows = None, []
    with open(path) as f:
        for line in f:
            p = line.rstrip("\n").split("\t")
            if p[0] == "S":
                head = {"model": p[1], "n": int(p[2]), "dropped": int(p[3]), "source": p[4]}
            elif p[0] == "E":
                rows.append({"kernel": p[2], "output": p[3], "n": int(p[4]), "max": float(p[5]), "rms": float(p[6]),
                             "ref": float(p[7]), "mismatch": int(p[8]), "worst": p[9] if len(p) > 9 else ""})
    return head, rows


def read_delta(path):
    """Lines of mechgen_delta_print_sweep (decimal) or of delta_print_sweep.elf (x + hex bits)."""
    out = {}
    with open(path, errors="replace") as f:
        for line in f:
            p = line.strip().split("\t")
            if not p or p[0] not in ("V", "IK", "IKREF", "ID", "IKGRID"):
                continue
            vals = []
            for x in p[1:]:
                if len(x) == 17 and x[0] == "x":
                    vals.append(struct.unpack(">d", bytes.fromhex(x[1:]))[0])
                else:
                    try:
                        vals.append(float(x))
                    except ValueError:
                        vals.append(x)
            if p[0] in ("IK", "ID"):
                who = vals[0]
                v = vals[1:]
                rec = {"points": int(v[0]), "unreachable": int(v[1]), "max": v[2], "rms": v[3], "at": v[4:7],
                       "worse": int(v[7])}
                if p[0] == "ID":
                    rec.update({"v_max": v[8], "a_max": v[9], "step_xy": v[10], "step_z": v[11], "max_q": v[12]})
                out[(p[0], who)] = rec
            elif p[0] == "IKGRID":
                out.setdefault("IKGRID", []).append(vals)
            else:
                out[p[0]] = vals
    return out


# ---- the report ------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repo", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--commands", required=True)
    ap.add_argument("--mechgen", default="mechgen")
    ap.add_argument("--run", action="append", default=[])
    ap.add_argument("--sweep", action="append", default=[])
    ap.add_argument("--delta", action="append", default=[])
    ap.add_argument("--failed", action="append", default=[], help="VARIANT=failed.txt of report.sh")
    args = ap.parse_args()
    generate_failures = []
    for spec in args.failed:
        variant, path = spec.split("=", 1)
        if os.path.exists(path):
            with open(path) as f:
                for line in f:
                    p = line.rstrip("\n").split("\t")
                    if len(p) >= 3:
                        generate_failures.append((variant, p[0], p[1], p[2].strip()))

    runs = {}
    for spec in args.run:
        name, path = spec.split("=", 1)
        runs[name] = Run(name, path)
    for r in runs.values():
        if r.variant in ("params", "bake"):
            print("report.py: measuring %s (static, and a traced QEMU run)" % r.name, file=sys.stderr)
            r.measure()
    sweeps = {}
    for spec in args.sweep:
        key, path = spec.split("=", 1)
        variant, domain, model = key.split(":")
        sweeps[(variant, domain, model)] = read_sweep(path)
    deltas = {}
    for spec in args.delta:
        key, path = spec.split("=", 1)
        variant, where = key.split(":")
        deltas[(variant, where)] = read_delta(path)
    with open(args.commands) as f:
        commands = [c.rstrip("\n") for c in f if c.strip()]

    base = runs.get("params_nme") or runs.get("params")
    man = base.man if base else None
    models = [m["name"] for m in man["models"]] if man else []
    kernels = {m["name"]: me.model_kernels(man, m) for m in man["models"]} if man else {}
    repo = os.path.abspath(args.repo)

    o = []
    w = o.append
    w("# The kernels on a microcontroller: Cortex-M4F costs and float error")
    w("")
    w("<!-- Generated by scripts/embedded/report.sh; do not edit. Regenerate with:")
    w("     scripts/embedded/report.sh            (writes docs/embedded.md; scratch in $TMPDIR) -->")
    w("")
    w("Every number below was measured by one run of")
    w("")
    w("```")
    w("scripts/embedded/report.sh")
    w("```")
    w("")
    w("from the committed `generated/` (%s) and the model files; the commands it ran are listed at "
      "the end. Tools: `%s`, `%s`, `%s`."
      % (", ".join("`%s`" % m for m in models), tool_version(["arm-none-eabi-gcc", "--version"]),
         tool_version(["qemu-system-arm", "--version"]), tool_version([args.mechgen, "version"])))
    hashes = []
    for m in models:
        h = os.path.join(repo, "generated", m, "mechgen_%s.h" % m)
        if os.path.exists(h):
            with open(h, errors="replace") as f:
                mm = re.search(r"FNV-1a ([0-9a-f]+)", f.read())
            if mm:
                hashes.append("%s.yaml %s" % (m, mm.group(1)))
    if hashes:
        w("Model files (FNV-1a, from the generated headers): %s." % ", ".join(hashes))
    w("")
    w("Target: Cortex-M4F (ARMv7E-M, FPv4-SP-D16 single-precision FPU), emulated by QEMU's "
      "`mps2-an386`. Compile flags of the kernels (the issue's firmware profile):")
    w("")
    w("```")
    if man:
        w(re.sub(r"\s+", " ", man["compile_flags"]).strip())
    w("```")
    w("")
    w("\"firmware build\" below adds `-fno-math-errno`. Without it GCC cannot use `VSQRT.F32` for "
      "`std::sqrt(float)` and calls newlib's `sqrtf`, a wrapper that sets the global `errno` for a "
      "negative argument; the kernels' own square root (`mechgen::sqrt`, runtime/mechgen/scalar.hpp) "
      "is `VSQRT.F32` in both builds and never sets `errno`, although a kernel, computing straight "
      "through, does take the root of a negative number outside the workspace (it then returns "
      "`outside_workspace`). The other functions of the table (`acos`, `atan2`, ...) are newlib's in both. "
      "Both builds are measured.")
    w("")

    # ---- done when ----
    delta = "prismatic_delta"
    if delta in models:
        w("## Done-when numbers of issue 5 (prismatic delta, float)")
        w("")
        w("Limits: flash ≤ 1 KiB (`inverse_kinematics`) and ≤ 2 KiB (`inverse_dynamics_task`), stack "
          "< 256 B, ≥ 100 kHz at 168 MHz (≤ 1680 cycles). Flash = everything the function reaches "
          "(its code, literal pools, the library functions it calls); stack = worst case over the "
          "static call tree (`-fstack-usage` frames); cycles = the Cortex-M4 TRM timings summed over "
          "the instructions the call executed on QEMU (worst of the input rows), library code included "
          "(\"traced\", see *Cycle estimates*); for the C++ functions, which QEMU does not call, the "
          "static one-pass estimate (exact for this straight-line code, library calls excluded).")
        w("")
        w("| kernel | build | entry point | flash [B] | stack [B] | cycles | max rate at 168 MHz [kHz] | within limits |")
        w("|---|---|---|--:|--:|--:|--:|---|")
        for k in ("inverse_kinematics", "inverse_dynamics_task"):
            for rn, build in (("params_nme", "firmware (-fno-math-errno)"), ("params", "issue's flags"),
                              ("bake_nme", "`--bake`, firmware")):
                run = runs.get(rn)
                if not run or not run.data:
                    continue
                entries = [(False, "C ABI `mechgen_%s_%s_f`" % (delta, k))]
                if run.no_errno:  # with errno the C++ function calls sqrtf, which the static estimate leaves out
                    entries.append((True, "C++ `%s<float>`" % k))
                for functions, entry in entries:
                    r = run.row(delta, k, "f", functions)
                    if r is None:
                        continue
                    cyc = cycles_for_rate(r) if not functions else r["cycles_est"]
                    lib = " + %d lib calls" % r["uncounted"] if functions and r["uncounted"] else ""
                    verdict = "yes"
                    miss = []
                    if r["flash_total"] > LIMITS[k]:
                        miss.append("flash +%d B" % (r["flash_total"] - LIMITS[k]))
                    if r["stack_max"] >= STACK_LIMIT:
                        miss.append("stack +%d B" % (r["stack_max"] - STACK_LIMIT + 1))
                    if CLOCK_HZ / cyc < MIN_RATE_HZ:
                        miss.append("cycles +%d" % (cyc - CLOCK_HZ / MIN_RATE_HZ))
                    if miss:
                        verdict = "no: " + ", ".join(miss)
                    w("| `%s` | %s | %s | %d | %s | %d%s%s | %s | %s |" % (
                        k, build, entry, r["flash_total"], stack_text(r), cyc,
                        " (traced)" if not functions and trace_max(r) is not None else " (static)", lib,
                        fmt_rate(cyc), verdict))
        w("")
        host = deltas.get(("params", "host"))
        target = deltas.get(("params", "target"))
        if host or target:
            w("Float error of the inverse kinematics over the Kossel's print volume (radius 85 mm, bed to "
              "300 mm above it, 1 mm × 1 mm × 10 mm grid; details in *Float versus double*): max over "
              "the points of the worst cart, against the double kernel:")
            w("")
            w("| where | points | emitted float IK, max / RMS [µm] | Marlin-style float IK, max / RMS [µm] | emitted ≤ Marlin (max) |")
            w("|---|--:|--:|--:|---|")
            verdicts = []
            for where, d in (("host (x86-64 SSE, no FMA)", host), ("target (Cortex-M4F in QEMU, VFMA)", target)):
                if not d:
                    continue
                e, mrl = d[("IK", "emitted")], d[("IK", "marlin")]
                verdicts.append((where.split()[0], e, mrl))
                w("| %s | %d | %.4f / %.4f | %.4f / %.4f | %s |" % (
                    where, e["points"], e["max"], e["rms"], mrl["max"], mrl["rms"],
                    "yes" if e["max"] <= mrl["max"] else "no, by %.4f µm (%.1f %%)" % (
                        e["max"] - mrl["max"], 100 * (e["max"] - mrl["max"]) / mrl["max"])))
            w("")
            lost = [(wh, e, mrl) for wh, e, mrl in verdicts if e["max"] > mrl["max"]]
            if lost:
                w("**Not met on the %s**: there the emitted IK's largest error exceeds the Marlin-style "
                  "one's by %s, so the ctest test `DeltaFloatError.EmittedIkNoWorseThanMarlinOverPrintRadius` "
                  "(host) fails. Both maxima are about 0.9 ulp of q at the top of the volume; which of the "
                  "two is larger changes with the grid (table under *Float versus double*), while the "
                  "emitted IK's RMS error is lower on every grid (%s) and it is the worse of the two at "
                  "fewer points." % (
                      " and ".join(wh for wh, _, _ in lost),
                      ", ".join("%.4f µm (%.1f %%)%s" % (e["max"] - mrl["max"],
                                                         100 * (e["max"] - mrl["max"]) / mrl["max"],
                                                         " on the " + wh if len(lost) > 1 else "")
                                for wh, e, mrl in lost),
                      ", ".join("%.4f against %.4f µm on the %s" % (e["rms"], mrl["rms"], wh)
                                for wh, e, mrl in verdicts)))
                w("")

    # ---- per-kernel tables ----
    w("## Cost per kernel")
    w("")
    w("Columns: **flash fn** the function's own bytes (literal pools included); **flash total** "
      "everything it reaches (the functions it calls and the constant tables they load, transitively; "
      "shared helpers such as `sqrtf` count for every kernel that uses them); **stack own** its frame "
      "(`-fstack-usage`), **stack max** the worst case over its static call tree, **stack run** the "
      "deepest use seen on QEMU over the 8 input rows (stack painting); **insns** instructions of the "
      "kernel's own code (its C ABI function and the model's functions it calls, each once: the "
      "straight-line code); **cycles static** the TRM timings over that code, one pass, each function "
      "once per call site, library calls excluded (`+N lib`; soft-float helpers at assumed costs, "
      "below); **executed** instructions the call executed on QEMU (worst row, library code "
      "included); **cycles traced** the TRM timings over those executed instructions (worst row); "
      "**kHz** 168 MHz / cycles traced. Input rows: `mechgen sample MODEL --every-kernel DIR --count 8 "
      "--seed 11` (consistent states, the ctest test's).")
    w("")
    for rn, title in (("params_nme", "Params&lt;T&gt; kernels, firmware build (-fno-math-errno)"),
                      ("bake_nme", "`--bake` kernels, firmware build (-fno-math-errno)")):
        run = runs.get(rn)
        if not run or not run.data:
            continue
        w("### %s — C ABI functions (`<prefix>_<model>_<kernel>_f/_d`)" % title)
        w("")
        w("| model | kernel | type | flash fn [B] | flash total [B] | stack own / max / run [B] | insns | "
          "cycles static | executed | cycles traced | kHz | library calls |")
        w("|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|---|")
        for r in run.data["rows"]:
            if r.get("missing"):
                w("| %s | %s | %s | missing |||||||||" % (r["model"], r["kernel"], TYP[r["scalar"]]))
                continue
            tm = trace_max(r)
            w("| %s | %s | %s | %d | %d | %s / %s / %s | %d | %d%s%s | %s | %s | %s | %s |" % (
                r["model"], r["kernel"], TYP[r["scalar"]], r["flash_fn"], r["flash_total"],
                r["stack_own"] if r["stack_own"] is not None else "?", stack_text(r),
                r["stack_run"] if r["stack_run"] is not None else "-", r["insns"], r["cycles_est"],
                " (loop)" if r["loops"] else "", " +%d lib" % r["uncounted"] if r["uncounted"] else "",
                insns_max(r) if insns_max(r) is not None else "-", tm if tm is not None else "-",
                fmt_rate(tm) if tm else "-", r["libcalls"] or "-"))
        w("")
        if run.data["functions"]:
            w("### %s — the C++ kernel functions themselves" % title)
            w("")
            w("The template instantiated for float/double, kept by taking its address "
              "(`kernel_fns_<model>_<f|d>.elf`), without the C ABI wrapper, which copies the input and "
              "output arrays (`std::array` temporaries), fills the parameters from the `param` array or "
              "the defaults, and calls or inlines the kernel. Static estimate only (QEMU does not call "
              "these); kHz from it.")
            w("")
            w("| model | kernel | type | flash fn [B] | flash total [B] | stack own / max [B] | insns | cycles static | kHz | library calls |")
            w("|---|---|---|--:|--:|--:|--:|--:|--:|---|")
            for r in run.data["functions"]:
                if r.get("missing"):
                    continue
                w("| %s | %s | %s | %d | %d | %s / %s | %d | %d%s%s | %s | %s |" % (
                    r["model"], r["kernel"], TYP[r["scalar"]], r["flash_fn"], r["flash_total"],
                    r["stack_own"] if r["stack_own"] is not None else "?", stack_text(r), r["insns"],
                    r["cycles_est"], " (loop)" if r["loops"] else "",
                    " +%d lib" % r["uncounted"] if r["uncounted"] else "",
                    fmt_rate(r["cycles_est"]) + ("+" if r["uncounted"] else ""), r["libcalls"] or "-"))
            w("")

    # errno versus no errno, params versus bake
    pairs = [(v, runs.get(v), runs.get(v + "_nme")) for v in ("params", "bake")]
    if any(a and b and a.data and b.data for _, a, b in pairs):
        w("### The issue's flags (with errno) against the firmware build, Params against `--bake`")
        w("")
        w("C ABI functions; flash total [B] and cycles traced (worst row), each as *issue's flags* / "
          "*-fno-math-errno*.")
        w("")
        head = "| model | kernel | type |"
        sep = "|---|---|---|"
        for v, a, b in pairs:
            if a and b and a.data and b.data:
                head += " %s flash [B] | %s cycles |" % (v, v)
                sep += "--:|--:|"
        w(head)
        w(sep)
        for r in base.data["rows"] if base and base.data else []:
            line = "| %s | %s | %s |" % (r["model"], r["kernel"], TYP[r["scalar"]])
            for v, a, b in pairs:
                if not (a and b and a.data and b.data):
                    continue
                ra, rb = a.row(r["model"], r["kernel"], r["scalar"]), b.row(r["model"], r["kernel"], r["scalar"])
                line += " %s / %s | %s / %s |" % (
                    ra["flash_total"] if ra else "-", rb["flash_total"] if rb else "-",
                    trace_max(ra) if ra and trace_max(ra) else "-", trace_max(rb) if rb and trace_max(rb) else "-")
            w(line)
        w("")
        tot = []
        for v, a, b in pairs:
            for run in (a, b):
                if run and run.data:
                    for t in run.data["totals"]:
                        tot.append("| %s | %s | %s | %d | %d |" % (
                            v, "-fno-math-errno" if run.no_errno else "issue's flags", "%s %s" % (t["model"], TYP[t["scalar"]]),
                            t["flash"], t["ram"]))
        if tot:
            w("Whole kernels-only images (every kernel of the model and scalar kept, shared code once), "
              "over the empty startup image:")
            w("")
            w("| variant | flags | model, type | flash [B] | RAM .data+.bss [B] |")
            w("|---|---|---|--:|--:|")
            o.extend(tot)
            w("")

    # ---- timings ----
    w("## Cycle estimates: instruction timings")
    w("")
    w(mk.timings_text())
    w("")
    w("Both estimates use this table. *Static*: each instruction of the kernel's own code once "
      "(conditional branches at 1 + P/2); exact for straight-line code, but a loop counts once and "
      "library code (libm's `sqrtf`, soft-float helpers) is left out or taken at the assumed costs. "
      "*Traced* (`scripts/embedded/mechgen_trace.py`): QEMU runs the test image one instruction per "
      "translation block (`-singlestep -d exec,nochain -dfilter <the kernels and what they reach>`); "
      "every instruction a call executed, from the caller's `BLX` to its return, library code "
      "included, is priced with the table, a branch at 1 + P when taken and 1 when not. Assumed on "
      "top of the TRM: zero-wait-state memory (code in SRAM, or a flash accelerator that hits, like "
      "the STM32F4's ART at 168 MHz), no stalls beyond the table, an instruction skipped by an IT "
      "block priced as executed. Real silicon adds flash wait states on misses and interrupt "
      "latency; the numbers are estimates, not measurements of a chip. The traced instruction counts "
      "agree with QEMU's `-icount` counts of the same calls (`measure_kernels.py`).")
    w("")

    # ---- float versus double ----
    w("## Float versus double over the workspace")
    w("")
    w("Computed on the host (`tests/embedded/host/float_error_sweep.cpp`, `mechgen_float_sweep`): "
      "every kernel, float against double, through the flat C ABI. The float kernel gets the state "
      "rounded to float and the default parameters as float; the reference is the double kernel on "
      "the same rounded state with the double parameters, so the error is what float arithmetic and "
      "float parameters add (not the rounding of the inputs). *max* and *RMS* absolute error over the "
      "states where both succeeded; *|ref| max* the largest reference value; *status ≠* states where "
      "only one of them succeeded. Units: the kernel's (SI), shown in µm for lengths (µm/s, µm/s² "
      "for their rates) and N or N·m for generalized forces; `SI` marks outputs without a unit in "
      "the header (closure residuals [m²], Jacobian entries, determinants, multipliers λ [N/m for "
      "the delta's squared-distance closure]).")
    w("")
    w("The host has no fused multiply-add here (x86-64 SSE; the sweep is built with "
      "`-ffp-contract=off`); the cross compiler contracts `a*b + c` into `VFMA.F32` on the target, "
      "so the target's float results differ in the last bits (the QEMU test checks them against the "
      "host within `tests/embedded/tolerances.cfg`). For the delta's inverse kinematics and "
      "inverse dynamics the print-volume sweep is also run on the target, below.")
    w("")
    for m in models:
        units = output_units(os.path.join(repo, "generated"), m)
        for domain in ("grid", "sample"):
            s = sweeps.get(("params", domain, m))
            if not s:
                continue
            head, rows = s
            sb = sweeps.get(("bake", domain, m))
            bake_rows = {(r["kernel"], r["output"]): r for r in (sb[1] if sb else [])}
            if domain == "grid":
                cfg = ""
                p = os.path.join(repo, "tests", "embedded", "sweeps.cfg")
                if os.path.exists(p):
                    with open(p) as f:
                        for line in f:
                            if line.startswith(m + " "):
                                cfg = line.split(None, 1)[1].strip()
                w("### %s: task-space grid (`tests/embedded/sweeps.cfg`)" % m)
                w("")
                w("`mechgen_float_sweep --model %s %s`: %d consistent states (a grid point's actuated "
                  "coordinates, rates and accelerations from the model's double inverse_kinematics, "
                  "inverse_velocity and inverse_acceleration), %d points dropped (a kernel returned a "
                  "status). See the comment in `sweeps.cfg` for what the grid covers." % (m, cfg, head["n"], head["dropped"]))
            else:
                w("### %s: `mechgen sample` states" % m)
                w("")
                w("`mechgen sample models/%s.yaml --count 2000 --seed 7`: %d consistent states drawn "
                  "around the model's home pose (actuated coordinates within ±10 %% of home, their "
                  "rates and accelerations in [−1, 1] SI units)." % (m, head["n"]))
            w("")
            w("One row per kernel and unit (max and |ref| max over those outputs, RMS over all of them).")
            w("")
            w("| kernel | outputs | unit | max | RMS | max, `--bake` | \\|ref\\| max | states | status ≠ |")
            w("|---|---|---|--:|--:|--:|--:|--:|--:|")
            for g in group_outputs(rows, units):
                scale, shown = SCALE.get(g["unit"], (1.0, g["unit"] or "SI"))
                bake = [bake_rows[(g["kernel"], o)] for o in g["outputs"] if (g["kernel"], o) in bake_rows]
                w("| %s | %s | %s | %.3g | %.3g | %s | %.3g | %d | %d |" % (
                    g["kernel"], names_text(g["outputs"]), shown, g["max"] * scale, g["rms"] * scale,
                    "%.3g" % (max(b["max"] for b in bake) * scale) if bake else "-", g["ref"] * scale, g["n"],
                    g["mismatch"]))
            w("")

    # ---- the delta against Marlin ----
    if any(k[1] in ("host", "target") for k in deltas):
        w("### prismatic_delta: emitted kernels against the hand-written Marlin-style ones")
        w("")
        w("`tests/embedded/host/delta_print_sweep.hpp`, the same sweep as the ctest test "
          "`test_delta_float_error`: the platform centre on a 1 mm × 1 mm grid over the Anycubic "
          "Kossel's print radius 85 mm, every 10 mm from the bed (z = PQ = 30 mm, nozzle on the bed) "
          "to 300 mm above it. At each point the emitted float IK "
          "(`mechgen_prismatic_delta_inverse_kinematics_f`, default parameters) and the hand-written "
          "Marlin-style float IK (`bench/handwritten/prismatic_delta_handwritten.hpp`: "
          "`make_invariants(Params<float>{})` once, then `inverse_kinematics`, Marlin's "
          "`z + sqrt(l² − dx² − dy²)`) get the same float point; the error is the worst cart's "
          "|q_float − q_double| against the emitted double IK at that point (itself checked against "
          "the hand-written IK in long double). *worse at* counts the points where that kernel's "
          "error is strictly larger than the other's. For the dynamics (2.5 mm × 2.5 mm × 15 mm grid, "
          "task velocity and acceleration drawn in balls of 0.3 m/s and 3 m/s², seeded), "
          "`inverse_dynamics_task` float against double for Q1..Q3, and the hand-written one.")
        w("")
        w("| variant | where | kernel | points | emitted max [µm or N] | emitted RMS | emitted worse at | "
          "Marlin-style max | Marlin-style RMS | Marlin-style worse at | emitted ≤ Marlin (max) |")
        w("|---|---|---|--:|--:|--:|--:|--:|--:|--:|---|")
        order = {"params": 0, "bake": 1, "host": 0, "target": 1}
        for (variant, where), d in sorted(deltas.items(), key=lambda x: (order.get(x[0][0], 9), order.get(x[0][1], 9))):
            for tag, kname in (("IK", "inverse_kinematics [µm]"), ("ID", "inverse_dynamics_task Q [N]")):
                e, mrl = d.get((tag, "emitted")), d.get((tag, "marlin"))
                if not e or not mrl:
                    continue
                fmt = "%.4f" if tag == "IK" else "%.3g"
                w("| %s | %s | %s | %d | %s | %s | %d | %s | %s | %d | %s |" % (
                    variant, "host" if where == "host" else "target (QEMU)", kname, e["points"],
                    fmt % e["max"], fmt % e["rms"], e["worse"], fmt % mrl["max"], fmt % mrl["rms"], mrl["worse"],
                    "yes" if e["max"] <= mrl["max"] else "no (+%s)" % (fmt % (e["max"] - mrl["max"]))))
            if "IKREF" in d:
                pass
        refs = ["%s/%s %.2g µm" % (v, wh, d["IKREF"][0]) for (v, wh), d in sorted(deltas.items()) if "IKREF" in d]
        if refs:
            w("")
            w("Reference check, max |emitted double IK − hand-written IK in long double| (double on the "
              "target): %s." % ", ".join(refs))
        w("")
        grids = [(v, d["IKGRID"]) for (v, wh), d in sorted(deltas.items()) if wh == "host" and "IKGRID" in d]
        if grids:
            w("")
            w("The same IK comparison on the host over other grids of the same volume:")
            w("")
            w("| variant | grid xy / z [mm] | points | emitted max / RMS [µm] | Marlin-style max / RMS [µm] | emitted ≤ Marlin (max) |")
            w("|---|---|--:|--:|--:|---|")
            for v, rows in grids:
                for g in rows:
                    w("| %s | %g / %g | %d | %.4f / %.4f | %.4f / %.4f | %s |" % (
                        v, g[0] * 1e3, g[1] * 1e3, int(g[2]), g[3], g[4], g[5], g[6], "yes" if g[3] <= g[5] else "no"))
        w("")
        pid, bid = deltas.get(("params", "host"), {}).get(("ID", "emitted")), deltas.get(("bake", "host"), {}).get(("ID", "emitted"))
        hid = deltas.get(("params", "host"), {}).get(("ID", "marlin"))
        if pid and bid and hid and pid["rms"] > hid["rms"] > bid["rms"]:
            w("For `inverse_dynamics_task` the Params kernel's float error is above the hand-written "
              "one's (RMS %.3g against %.3g N on the host) and the baked kernel's below it (%.3g N). "
              "That is what one expects from where the parameter-only subexpressions are rounded: the "
              "Params kernel recomputes them in float on every call (`m_plat*g + 3*m_link*g`, "
              "`(s_B − s_P)*√3/6`, …: a rounding each), `--bake` folds them exactly into literals "
              "(one rounding each), and the hand-written code computes fewer of them once "
              "(`make_invariants`). A generator option that hoists them into a prepared struct, "
              "computed once when the parameters are set (it may use double: it runs once), would give "
              "the Params kernels the baked accuracy and most of its speed." % (pid["rms"], hid["rms"], bid["rms"]))
            w("")
        w("Both float IKs carry the same errors: the rounding of the parameters to float "
          "(l = 0.218 m is 0.0075 µm off as a float), of the tower positions, of `l² − dx² − dy²`, of "
          "the square root and of the final `z + √…`, which alone is up to half an ulp of q (q is "
          "0.15–0.56 m: 0.015–0.030 µm). The worst point is therefore a matter of which way a few "
          "roundings go: the two maxima differ by a small fraction of an ulp, while a step of a "
          "typical delta printer is 12.5 µm.")
        w("")

    # ---- options ----
    w("## Options firmware needs: `--bake`, `--c-prefix`, `--namespace`")
    w("")
    w("Each variant is generated into the scratch folder with `mechgen generate` and put through the "
      "whole embedded test (cross build with `-Werror`, QEMU run of every kernel compared with the "
      "host, symbol check of the kernels-only images, and the C++ kernel-function images built from "
      "the variant's namespace): ")
    w("")
    w("| variant | flags | result |")
    w("|---|---|---|")
    for name, run in sorted(runs.items()):
        verdict = "passed" if run.passed else "**failed**"
        fails = [l for l in run.summary_lines() if l.startswith("FAIL")]
        if fails:
            verdict += ": " + "; ".join(fails[:3])
        w("| %s | %s | %s |" % (VARIANT_TEXT.get(run.variant, run.variant),
                                "-fno-math-errno" if run.no_errno else "issue's flags", verdict))
    w("")
    if generate_failures:
        w("The generator itself failed for (the variant's embedded test then runs without that model):")
        w("")
        for variant, model, opts, msg in generate_failures:
            w("- `mechgen generate models/%s.yaml %s`: `%s`" % (model, opts, msg))
        w("")
    warn = sorted(set(re.sub(r" from .*$", "", l.replace("warning symbols: ", ""))
                      for run in runs.values() for l in run.summary_lines() if l.startswith("warning")))
    if warn:
        w("Warnings of the symbol check (not failures):")
        w("")
        for l in warn:
            w("- " + l)
        w("")

    # ---- commands ----
    w("## The commands that made these numbers")
    w("")
    w("`scripts/embedded/report.sh` ran, in this order (`$BUILD` = its scratch folder, paths relative "
      "to the repository):")
    w("")
    w("```")
    o.extend(commands)
    w("```")
    w("")
    w("The sizes, stacks and cycle estimates come from `scripts/embedded/report.py` reading each run's "
      "images (`arm-none-eabi-readelf/objdump`, the `.su`/`.ci` files of `-fstack-usage "
      "-fcallgraph-info=su`) and running each test image once more under the trace "
      "(`scripts/embedded/mechgen_trace.py`); `scripts/embedded/measure_kernels.py --build-dir "
      "$BUILD/runs/<run>/target --trace` prints the same numbers for one run.")
    text = "\n".join(o) + "\n"
    with open(args.out, "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
