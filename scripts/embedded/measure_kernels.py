#!/usr/bin/env python3
"""Per-kernel costs on the Cortex-M4F, as a Markdown table on stdout.

For every model of a cross build (embedded_manifest.json) and every kernel of its X-macro, float
and double, from the kernels-only images (minimal startup + the model, --gc-sections):

  flash fn        bytes of the kernel's own function (symbol size; literal pools included)
  flash total     bytes of everything the kernel reaches (its function, the functions it calls, and
                  the constant tables they load, transitively; shared helpers count for each kernel)
  stack own       the kernel function's own frame (-fstack-usage / -fcallgraph-info=su)
  stack max       worst case over the static call tree (own frames from .su where the compiler
                  wrote them, else from each library function's prologue)
  stack run       deepest stack seen on QEMU over the input rows (stack painting; only the paths
                  those rows took)
  insns           instructions of the kernel's own code: its C-ABI function and the functions of
                  the model's translation unit it calls (templates not inlined), each once
  cycles own      static Cortex-M4F cycles of that code, each function once per call site (TRM
                  timings below); a loop counts once ('loop' marks kernels with one)
  lib calls       library calls per kernel call (xN: N times): soft-float helpers, libm, libc
  cycles est.     cycles own + the soft-float helpers at the assumed costs below; libm/libc calls
                  have no cost here ('+ N lib' says how many: see 'executed')
  executed        instructions the call really executed on QEMU (-icount, SysTick), mean and max
                  over the input rows, library code included; rows a kernel does not run show '-'
  cycles trace    (--trace) the TRM timings summed over the instructions each call executed on
                  QEMU, library code and every loop iteration included, each branch priced as
                  taken or not (mechgen_trace.py); mean and max over the input rows

usage: measure_kernels.py --build-dir BUILD/target [--qemu-output qemu_output.txt] [--no-qemu] [--trace]
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
from collections import defaultdict

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mechgen_elf as me  # noqa: E402

ICOUNT_SHIFT = 6


def run_icount(image, timeout=120):
    """Runs the QEMU image with -icount and --icount; returns {(model, kernel, s): [insns per row]}."""
    qemu = shutil.which("qemu-system-arm")
    if not qemu or not os.path.exists(image):
        return None
    cmd = [qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "null",
           "-icount", "shift=%d,align=off,sleep=off" % ICOUNT_SHIFT,
           "-semihosting-config", "enable=on,target=native", "-kernel", image, "-append", "--icount"]
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       universal_newlines=True, timeout=timeout)
    ticks = defaultdict(list)
    calib = {}
    for line in p.stdout.splitlines():
        f = line.split()
        if len(f) == 6 and f[0] == "T":
            if f[1] == "-":
                calib[int(f[4])] = int(f[5])
            else:
                ticks[(f[1], f[2], f[3])].append(int(f[5]))
    if 0 not in calib or 1 not in calib or calib[1] <= calib[0]:
        return None
    per_insn = (calib[1] - calib[0]) / 2000.0   # ticks per executed instruction
    # The empty call executes 2 instructions (movs r0, #0; bx lr) inside the timed window.
    return {k: [max(0.0, (t - calib[0]) / per_insn + 2) for t in v] for k, v in ticks.items()}


def run_stack(qemu_output):
    stack = {}
    if qemu_output and os.path.exists(qemu_output):
        with open(qemu_output, errors="replace") as f:
            for line in f:
                p = line.split()
                if len(p) == 5 and p[0] == "S":
                    stack[(p[1], p[2], p[3])] = int(p[4].split("=")[1])
    return stack


def short_call(img, name):
    if name.startswith("__aeabi_"):
        return name[len("__aeabi_"):]
    d = img.demangle(name)
    prev = None
    while prev != d:  # drop template arguments, innermost first
        prev, d = d, re.sub(r"<[^<>]*>", "", d)
    d = d.replace("(anonymous namespace)", "")
    d = d.split("(")[0].split()[-1] if d.split("(")[0].split() else d
    return d.split("::")[-1] + (".part" if ".part." in name else "")


def reach_bytes(img, root, baseline_names):
    parent = img.reachable(root, include_refs=True)
    total = 0
    for n in parent:
        if n in baseline_names:
            continue
        sym = img.symbols.get(n)
        if sym:
            total += sym[1]
    return total


def _libcalls_text(img, est):
    return " ".join("%s%s" % (short_call(img, c), "x%d" % n if n > 1 else "")
                    for c, n in sorted(est["libcalls"].items(), key=lambda x: (-x[1], x[0])))


def _cost_row(img, fn, su, baseline_names):
    """Static costs of function fn of image img (su: own frames of the model's code)."""
    f = img.functions[fn]
    smax, _, snotes = img.max_stack(fn, su)
    est = img.estimate_cycles(fn, set(su))
    return {"flash_fn": f.size, "flash_total": reach_bytes(img, fn, baseline_names),
            "stack_own": su.get(fn), "stack_max": smax, "stack_notes": snotes, "insns": est["insns"],
            "own_cycles": est["own_cycles"], "loops": est["loops"], "libcalls": _libcalls_text(img, est),
            "cycles_est": est["cycles"], "uncounted": sum(est["uncounted"].values()),
            "symbol": img.demangle(fn)}


def collect(man, qemu_output=None, executed=None, trace=None, cc=None):
    """Every number of the tables, as data: {"rows": [...], "functions": [...], "totals": [...]}.
    rows: one dict per (model, kernel, scalar) for the C ABI functions of the kernels-only images;
    functions: the same for the C++ kernel functions of the kernel-function images (when built);
    executed / trace: the results of run_icount / mechgen_trace.trace_cycles, if any."""
    prefix = man["cross_prefix"]
    baseline = me.Image(man["baseline_image"], prefix)
    baseline_names = set(baseline.alias.get(n, n) for n in baseline.symbols)
    stack_run = run_stack(qemu_output)
    rows, functions, totals = [], [], []
    for m in man["models"]:
        kernels = me.model_kernels(man, m, cc)
        su = me.read_su_frames(m["object_dir"])
        imgs = {s: me.Image(m["kernels_only"][s], prefix) for s in ("f", "d")}
        for s in ("f", "d"):
            totals.append({"model": m["name"], "scalar": s,
                           "flash": imgs[s].flash_bytes() - baseline.flash_bytes(),
                           "ram": imgs[s].ram_bytes() - baseline.ram_bytes()})
        for k in kernels:
            for s in ("f", "d"):
                img = imgs[s]
                fn = me.c_function(m, k, s)
                row = {"model": m["name"], "kernel": k, "scalar": s, "function": fn}
                if fn in img.functions:
                    row.update(_cost_row(img, fn, su, baseline_names))
                    row["stack_run"] = stack_run.get((m["name"], k, s))
                    row["executed"] = (executed or {}).get((m["name"], k, s))
                    row["trace"] = (trace or {}).get((m["name"], k, s))
                else:
                    row["missing"] = True
                rows.append(row)
        # the C++ kernel functions themselves: the keep table lists them in X-macro order
        for s in ("f", "d"):
            path = m.get("kernel_functions", {}).get(s)
            if not path or not os.path.exists(path):
                continue
            img = me.Image(path, prefix)
            fsu = me.read_su_frames(m["kernel_functions_object_dirs"][s])
            table = "mechgen_keep_functions_%s_%s" % (m["name"], s)
            if table not in img.symbols:
                continue
            addrs = img.words(table)
            for k, a in zip(kernels, addrs):
                fn = img.symbol_at(a & ~1)
                fn = img.alias.get(fn, fn)
                row = {"model": m["name"], "kernel": k, "scalar": s, "function": fn}
                if fn in img.functions:
                    row.update(_cost_row(img, fn, fsu, baseline_names))
                else:
                    row["missing"] = True
                functions.append(row)
    return {"rows": rows, "functions": functions, "totals": totals}


def _mean_max(v):
    return "%.0f / %.0f" % (sum(v) / len(v), max(v)) if v else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--qemu-output", help="output of the QEMU run (for the 'stack run' column)")
    ap.add_argument("--no-qemu", action="store_true", help="skip the -icount run ('executed' column)")
    ap.add_argument("--trace", action="store_true",
                    help="also run the traced QEMU image ('cycles trace' column, mechgen_trace.py)")
    ap.add_argument("--cc", help="C preprocessor driver for the X-macro (default: the cross gcc)")
    args = ap.parse_args()

    man = me.load_manifest(args.build_dir)
    executed = None if args.no_qemu else run_icount(man["qemu_image"])
    trace = None
    if args.trace and not args.no_qemu:
        import mechgen_trace  # noqa: E402
        trace = mechgen_trace.trace_cycles(man)
    data = collect(man, args.qemu_output, executed, trace, args.cc)
    typ = {"f": "float", "d": "double"}

    out = []
    out.append("## Kernel costs on Cortex-M4F (arm-none-eabi-gcc -Os, FPv4-SP hard-float)\n")
    out.append("| model | kernel | type | flash fn [B] | flash total [B] | stack own [B] | stack max [B] | "
               "stack run [B] | insns | cycles own | lib calls | cycles est. | executed (mean / max) |"
               + (" cycles trace (mean / max) |" if trace is not None else ""))
    out.append("|---|---|---|--:|--:|--:|--:|--:|--:|--:|---|--:|--:|" + ("--:|" if trace is not None else ""))
    for r in data["rows"]:
        if r.get("missing"):
            out.append("| %s | %s | %s | (missing from image) |||||||||||" % (r["model"], r["kernel"], r["scalar"]))
            continue
        line = "| %s | %s | %s | %d | %d | %s | %d%s | %s | %d | %d%s | %s | %d%s | %s |" % (
            r["model"], r["kernel"], typ[r["scalar"]], r["flash_fn"], r["flash_total"],
            r["stack_own"] if r["stack_own"] is not None else "?", r["stack_max"],
            " (%s)" % ", ".join(r["stack_notes"]) if r["stack_notes"] else "",
            r["stack_run"] if r["stack_run"] is not None else "-", r["insns"], r["own_cycles"],
            " (loop)" if r["loops"] else "", r["libcalls"] or "-", r["cycles_est"],
            " + %d lib" % r["uncounted"] if r["uncounted"] else "", _mean_max(r["executed"]))
        if trace is not None:
            line += " %s |" % _mean_max([c for c, _ in r["trace"] or []])
        out.append(line)
    out.append("")
    out.append("| model | type | kernels-only image: flash over the startup [B] | RAM (.data+.bss) [B] |")
    out.append("|---|---|--:|--:|")
    for t in data["totals"]:
        out.append("| %s | %s | %d | %d |" % (t["model"], typ[t["scalar"]], t["flash"], t["ram"]))
    if data["functions"]:
        out.append("")
        out.append("C++ kernel functions themselves (kernel_fns_<model>_<f|d>.elf, no C ABI wrapper):\n")
        out.append("| model | kernel | type | flash fn [B] | flash total [B] | stack own [B] | stack max [B] | "
                   "insns | cycles own | lib calls | cycles est. |")
        out.append("|---|---|---|--:|--:|--:|--:|--:|--:|---|--:|")
        for r in data["functions"]:
            if r.get("missing"):
                out.append("| %s | %s | %s | (missing from image) ||||||||" % (r["model"], r["kernel"], r["scalar"]))
                continue
            out.append("| %s | %s | %s | %d | %d | %s | %d | %d | %d%s | %s | %d%s |" % (
                r["model"], r["kernel"], typ[r["scalar"]], r["flash_fn"], r["flash_total"],
                r["stack_own"] if r["stack_own"] is not None else "?", r["stack_max"], r["insns"],
                r["own_cycles"], " (loop)" if r["loops"] else "", r["libcalls"] or "-", r["cycles_est"],
                " + %d lib" % r["uncounted"] if r["uncounted"] else ""))
    out.append("")
    out.append("Columns:\n")
    out.append("```")
    out.append(__doc__.split("\n\n")[2].rstrip())
    out.append("```")
    out.append("")
    out.append(timings_text())
    if executed is None and not args.no_qemu:
        out.append("\n(No 'executed' column: qemu-system-arm or the QEMU image is missing.)")
    print("\n".join(out))
    return 0


def timings_text():
    """The Markdown paragraph that states the instruction timings of the estimates."""
    out = ["Static cycle timings (ARM Cortex-M4 TRM r0p1, Table 3-1 and FPU Table 7-1; "
           "P = pipeline refill = %d):\n" % me.P_REFILL]
    out.append("| instruction | cycles |")
    out.append("|---|---|")
    for what, c in me.TIMINGS_DOC:
        out.append("| %s | %s |" % (what, c))
    out.append("")
    out.append("Double arithmetic is soft-float (FPv4-SP has no double unit). Assumed costs of libgcc's "
               "helpers (normal operands, call included; not from the TRM): " +
               ", ".join("%s %d" % (n[len("__aeabi_"):], c) for n, c in sorted(me.LIBCALL_CYCLES.items(),
                                                                                key=lambda x: x[0])
                         if not n.startswith("__aeabi_dcmp") and not n.startswith("__aeabi_cd")) +
               ", compares 20-25.")
    return "\n".join(out)


if __name__ == "__main__":
    sys.exit(main())
