#!/usr/bin/env python3
"""Symbol check of the kernels-only images: what the generated kernels drag into firmware.

For every model of the build (embedded_manifest.json in the cross build directory) there are two
kernels-only images, one keeping the float kernels and one keeping the double kernels, each linked
with --gc-sections from minimal startup + the model's translation unit. Whatever symbol such an
image holds beyond the empty baseline image is there because a kernel needs it. Fails when

  * any kernel needs the heap (malloc, free, operator new/delete, ...), the C++ exception/RTTI
    runtime (__cxa_*, unwinder, type info) or formatted output (printf family), or
  * a float kernel needs double-precision arithmetic (__aeabi_d*, conversions to or from double,
    double compares: FPv4-SP has no double hardware, so any of these means a double crept in),

and names, for each offending symbol, the kernel and the call chain that reaches it. Reports as
warnings (no failure) global mutable state pulled in through libm (errno) and .data/.bss growth.

usage: check_symbols.py --build-dir BUILD/target [--cc cc]
"""

import argparse
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mechgen_elf as me  # noqa: E402


def check_image(img, baseline, kernels, m, scalar):
    """Returns (violations, warnings, kernel_symbols_missing)."""
    violations, warnings = [], []
    model = m["name"]
    base = set(baseline.alias.get(n, n) for n in baseline.symbols)
    names = set(img.alias.get(n, n) for n in img.symbols)
    roots = [me.c_function(m, k, scalar) for k in kernels]
    missing = [r for r in roots if r not in img.functions]
    reach = {r: img.reachable(r) for r in roots if r in img.functions}

    def category(sym):
        for pat, what in me.FORBIDDEN:
            if pat.search(sym):
                return what
        if scalar == "f" and me.DOUBLE_HELPER.search(sym):
            return "double-precision arithmetic in a float kernel"
        return None

    typ = "float" if scalar == "f" else "double"
    attributed = set()
    kernel_of = dict(zip(roots, kernels))
    for root, parent in reach.items():
        by_cat = {}
        for sym in parent:
            cat = category(sym)
            if cat is None:
                continue
            attributed.add(sym)
            chain = me.Image.chain(parent, sym)
            via = chain[1] if len(chain) > 1 else sym
            cur = by_cat.setdefault(cat, {})
            if via not in cur or len(chain) < len(cur[via]):
                cur[via] = chain
        for cat, vias in sorted(by_cat.items()):
            example = min(vias.values(), key=len)
            violations.append("%s/%s %s: %s, through %s; e.g. %s" % (
                model, kernel_of[root], typ, cat, ", ".join(sorted(img.demangle(v) for v in vias)),
                " -> ".join(img.demangle(n) for n in example)))
    stray = sorted(sym for sym in names if category(sym) and sym not in attributed)
    if stray and not violations:
        violations.append("%s %s: the image holds %s, not reached from any kernel's code (data or address "
                          "reference?)" % (model, typ, ", ".join(img.demangle(x) for x in stray)))

    state = sorted(sym for sym in names - base if me.MUTABLE_STATE_HINT.match(sym))
    if state:
        users = sorted(set(r for r, p in reach.items() for sym in state if sym in p))
        warnings.append("%s %s: kernels reach global mutable state %s (libm's errno; -fno-math-errno "
                        "avoids it) from %s" % (model, "float" if scalar == "f" else "double",
                                                ", ".join(state), ", ".join(users) or "?"))
    ram = img.ram_bytes() - baseline.ram_bytes()
    if ram > 0:
        warnings.append("%s %s: kernels add %d bytes of .data/.bss (static storage)" % (
            model, "float" if scalar == "f" else "double", ram))
    return violations, warnings, missing


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", required=True, help="cross build directory (has embedded_manifest.json)")
    ap.add_argument("--cc", help="C preprocessor driver for the X-macro (default: the cross gcc)")
    args = ap.parse_args()

    man = me.load_manifest(args.build_dir)
    prefix = man["cross_prefix"]
    args.cc = args.cc or prefix + "gcc"
    baseline = me.Image(man["baseline_image"], prefix)
    failures, n_checked = 0, 0
    for m in man["models"]:
        kernels = me.model_kernels(man, m, args.cc)
        for scalar in ("f", "d"):
            img = me.Image(m["kernels_only"][scalar], prefix)
            violations, warnings, missing = check_image(img, baseline, kernels, m, scalar)
            n_checked += 1
            label = "%s %s" % (m["name"], "float" if scalar == "f" else "double")
            for k in missing:
                print("FAIL symbols: %s: kernel function %s is not in the image" % (label, k))
            for v in violations:
                print("FAIL symbols: " + v)
            for w in warnings:
                print("warning symbols: " + w)
            if violations or missing:
                failures += 1
            else:
                extra = len(set(img.symbols) - set(baseline.symbols))
                print("ok   symbols: %s: %d kernels, %d symbols beyond startup, flash +%d bytes, "
                      "no heap/exceptions/printf%s" % (
                          label, len(kernels), extra, img.flash_bytes() - baseline.flash_bytes(),
                          ", no double arithmetic" if scalar == "f" else ""))
    print("symbols: %d passed, %d failed" % (n_checked - failures, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
