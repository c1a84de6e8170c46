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

usage: measure_kernels.py --build-dir BUILD/target [--qemu-output qemu_output.txt] [--no-qemu]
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--qemu-output", help="output of the QEMU run (for the 'stack run' column)")
    ap.add_argument("--no-qemu", action="store_true", help="skip the -icount run ('executed' column)")
    ap.add_argument("--cc", help="C preprocessor driver for the X-macro (default: the cross gcc)")
    args = ap.parse_args()

    man = me.load_manifest(args.build_dir)
    prefix = man["cross_prefix"]
    args.cc = args.cc or prefix + "gcc"
    baseline = me.Image(man["baseline_image"], prefix)
    baseline_names = set(baseline.alias.get(n, n) for n in baseline.symbols)
    stack_run = run_stack(args.qemu_output)
    executed = None if args.no_qemu else run_icount(man["qemu_image"])

    out = []
    out.append("## Kernel costs on Cortex-M4F (arm-none-eabi-gcc -Os, FPv4-SP hard-float)\n")
    out.append("| model | kernel | type | flash fn [B] | flash total [B] | stack own [B] | stack max [B] | "
               "stack run [B] | insns | cycles own | lib calls | cycles est. | executed (mean / max) |")
    out.append("|---|---|---|--:|--:|--:|--:|--:|--:|--:|---|--:|--:|")
    totals = []
    for m in man["models"]:
        kernels = me.kernel_names(m["header"], m["name"], man["include_dirs"], args.cc)
        su = me.read_su_frames(m["object_dir"])
        own_code = set(su)
        imgs = {s: me.Image(m["kernels_only"][s], prefix) for s in ("f", "d")}
        for s in ("f", "d"):
            totals.append((m["name"], "float" if s == "f" else "double",
                           imgs[s].flash_bytes() - baseline.flash_bytes(), imgs[s].ram_bytes() - baseline.ram_bytes()))
        for k in kernels:
            for s in ("f", "d"):
                img = imgs[s]
                fn = "mechgen_%s_%s_%s" % (m["name"], k, s)
                if fn not in img.functions:
                    out.append("| %s | %s | %s | (missing from image) |||||||||||" % (m["name"], k, s))
                    continue
                f = img.functions[fn]
                smax, _, snotes = img.max_stack(fn, su)
                est = img.estimate_cycles(fn, own_code)
                calls_txt = " ".join("%s%s" % (short_call(img, c), "x%d" % n if n > 1 else "")
                                     for c, n in sorted(est["libcalls"].items(), key=lambda x: (-x[1], x[0])))
                ex = "-"
                if executed is not None and (m["name"], k, s) in executed:
                    v = executed[(m["name"], k, s)]
                    ex = "%.0f / %.0f" % (sum(v) / len(v), max(v))
                srun = stack_run.get((m["name"], k, s))
                n_unc = sum(est["uncounted"].values())
                out.append("| %s | %s | %s | %d | %d | %s | %d%s | %s | %d | %d%s | %s | %d%s | %s |" % (
                    m["name"], k, "float" if s == "f" else "double", f.size,
                    reach_bytes(img, fn, baseline_names), su.get(fn, "?"), smax,
                    " (%s)" % ", ".join(snotes) if snotes else "",
                    srun if srun is not None else "-", est["insns"], est["own_cycles"],
                    " (loop)" if est["loops"] else "", calls_txt or "-", est["cycles"],
                    " + %d lib" % n_unc if n_unc else "", ex))
    out.append("")
    out.append("| model | type | kernels-only image: flash over the startup [B] | RAM (.data+.bss) [B] |")
    out.append("|---|---|--:|--:|")
    for name, typ, fl, ram in totals:
        out.append("| %s | %s | %d | %d |" % (name, typ, fl, ram))
    out.append("")
    out.append("Columns:\n")
    out.append("```")
    out.append(__doc__.split("\n\n")[2].rstrip())
    out.append("```")
    out.append("")
    out.append("Static cycle timings (ARM Cortex-M4 TRM r0p1, Table 3-1 and FPU Table 7-1; "
               "P = pipeline refill = %d):\n" % me.P_REFILL)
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
    if executed is None and not args.no_qemu:
        out.append("\n(No 'executed' column: qemu-system-arm or the QEMU image is missing.)")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
