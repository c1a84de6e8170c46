#!/usr/bin/env python3
"""Writes docs/performance.md from one run of the benchmarks (python3 standard library only).

Runs bench/'s mechgen_bench (Google Benchmark, JSON output, repetitions with random interleaving),
takes the median CPU time per call of every <model>/<kernel>/<variant>, and computes every ratio
within that run. Adds, per model: the operation counts the emitted headers state (plus what they
spend on parameters alone, and their branches), the hand-written counts, the counts before and
after optimisation (`mechgen check`), and the time and peak memory of `mechgen generate` into a
scratch folder. Then states, for each of issue 6's targets, whether this run meets it and, if not,
by how much and why.

Usually run through scripts/bench/report.sh, which builds first.
"""

import argparse
import datetime
import glob
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

# The kernel names every model shares (docs/architecture.md), in the order the tables list them; the
# `_warm` rows are the same kernels started from the previous pose.
KERNEL_ORDER = [
    "closure", "jacobians", "singularity", "inverse_kinematics", "forward_kinematics",
    "forward_kinematics_warm", "inverse_velocity", "forward_velocity", "inverse_acceleration",
    "forward_acceleration", "inverse_dynamics", "inverse_dynamics_task", "inverse_dynamics_joint",
    "inverse_dynamics_joint_warm", "mass_matrix", "forward_dynamics", "forward_dynamics_joint",
    "static_forces", "energy", "power", "rod_tension",
]
VARIANT_ORDER = ["emitted_double", "emitted_float", "handwritten_double", "handwritten_float",
                 "reference", "generic_numeric"]
VARIANT_TITLE = {
    "emitted_double": "emitted double", "emitted_float": "emitted float",
    "handwritten_double": "hand-written double", "handwritten_float": "hand-written float",
    "reference": "reference (Eigen)", "generic_numeric": "generic numeric",
    "emitted_c_abi": "emitted C ABI double", "sympy": "SymPy cse C99 double",
    "emitted_prepared": "emitted prepared double", "emitted_prepared_c_abi": "emitted prepared C ABI double",
}
# Issue 6: "every emitted dynamics kernel at least 20× faster than the reference/generic numeric path":
# the generic numeric path (finite differences, assembled M and h, LU), the numeric reference. The
# hand-written Eigen references of tests/reference are closed forms of the same equations; the
# report gives the ratio to them for scale, not as a target. Issue 13 sets the same target for the
# forward dynamics and the reduced mass matrix.
DYNAMICS_KERNELS = ["inverse_dynamics", "inverse_dynamics_task", "inverse_dynamics_joint",
                    "inverse_dynamics_joint_warm", "mass_matrix", "forward_dynamics", "forward_dynamics_joint",
                    "static_forces", "energy", "power", "rod_tension"]
DYNAMICS_FACTOR = 20.0
# Issue 6: emitted kernel / hand-written closed form, at most this ratio (double, one run).
CLOSED_FORM_TARGETS = [
    # model, kernel (row), hand-written variant, limit, what
    ("prismatic_delta", "inverse_kinematics", "handwritten_double", 1.15,
     "emitted `inverse_kinematics` within 1.15× of the hand-written Marlin-style IK"),
    ("prismatic_delta", "inverse_dynamics_task", "handwritten_double", 1.2,
     "emitted `inverse_dynamics_task` within 1.2× of the hand-written eqs. 6–8 + 13–14"),
    ("prismatic_delta", "forward_kinematics", "handwritten_double", 2.5,
     "emitted `forward_kinematics` (no warm start) within 2.5× of closed-form trilateration"),
    ("prismatic_delta", "forward_kinematics_warm", "handwritten_double", 2.5,
     "emitted `forward_kinematics` (warm start x − ẋ·1 ms) within 2.5× of closed-form trilateration"),
    # not in the issue: the delta's direct-kinematics limit applied to CaPaMan's eq. 1, for comparison
    ("capaman", "forward_kinematics", "handwritten_double", 2.5,
     "(by analogy, not an issue target) CaPaMan `forward_kinematics` within 2.5× of eq. 1 in closed form"),
    ("capaman", "forward_kinematics_warm", "handwritten_double", 2.5,
     "(by analogy, not an issue target) CaPaMan `forward_kinematics` (warm start) within 2.5× of eq. 1"),
]


# Issue 14: the emitted kernel (through the C++ template and through the C ABI) against a peer,
# at most this ratio (double, one run): model, kernel, emitted variant, peer variant, limit, what.
ISSUE14_TARGETS = [
    ("prismatic_delta", "inverse_dynamics_task", "emitted_double", "sympy", 0.9,
     "`inverse_dynamics_task`, template, ≤ 0.9× SymPy cse + C99"),
    ("prismatic_delta", "inverse_dynamics_task", "emitted_c_abi", "sympy", 0.9,
     "`inverse_dynamics_task`, C ABI, ≤ 0.9× SymPy cse + C99 (both out of line)"),
    ("prismatic_delta", "inverse_dynamics_task", "emitted_double", "handwritten_double", 1.0,
     "`inverse_dynamics_task`, template, ≤ 1.0× hand-written eqs. 6–8 + 13–14"),
    ("prismatic_delta", "inverse_dynamics_task", "emitted_c_abi", "handwritten_double", 1.0,
     "`inverse_dynamics_task`, C ABI, ≤ 1.0× hand-written (inlined)"),
    ("prismatic_delta", "inverse_kinematics", "emitted_double", "handwritten_double", 1.0,
     "`inverse_kinematics`, template, ≤ 1.0× Marlin-style IK"),
    ("prismatic_delta", "inverse_kinematics", "emitted_c_abi", "handwritten_double", 1.0,
     "`inverse_kinematics`, C ABI, ≤ 1.0× Marlin-style IK (inlined)"),
    ("prismatic_delta", "forward_kinematics", "emitted_double", "handwritten_double", 1.3,
     "`forward_kinematics`, template, ≤ 1.3× trilateration"),
    ("prismatic_delta", "forward_kinematics", "emitted_c_abi", "handwritten_double", 1.3,
     "`forward_kinematics`, C ABI, ≤ 1.3× trilateration (inlined)"),
    ("capaman", "forward_kinematics", "emitted_double", "handwritten_double", 2.5,
     "CaPaMan `forward_kinematics` (cold), template, ≤ 2.5× eq. 1 in closed form"),
    # the prepared form (prepare_<kernel> once, as the hand-written code makes its invariants once)
    ("prismatic_delta", "inverse_dynamics_task", "emitted_prepared", "handwritten_double", 1.0,
     "`inverse_dynamics_task`, prepared, template, ≤ 1.0× hand-written eqs. 6–8 + 13–14"),
    ("prismatic_delta", "inverse_dynamics_task", "emitted_prepared_c_abi", "handwritten_double", 1.0,
     "`inverse_dynamics_task`, prepared, C ABI, ≤ 1.0× hand-written (inlined)"),
    ("prismatic_delta", "inverse_kinematics", "emitted_prepared", "handwritten_double", 1.0,
     "`inverse_kinematics`, prepared, template, ≤ 1.0× Marlin-style IK"),
    ("prismatic_delta", "inverse_kinematics", "emitted_prepared_c_abi", "handwritten_double", 1.0,
     "`inverse_kinematics`, prepared, C ABI, ≤ 1.0× Marlin-style IK (inlined)"),
    ("prismatic_delta", "forward_kinematics", "emitted_prepared", "handwritten_double", 1.3,
     "`forward_kinematics`, prepared, template, ≤ 1.3× trilateration"),
    ("prismatic_delta", "forward_kinematics", "emitted_prepared_c_abi", "handwritten_double", 1.3,
     "`forward_kinematics`, prepared, C ABI, ≤ 1.3× trilateration (inlined)"),
]


# ------------------------------------------------------------------------------------------------
# Running things
# ------------------------------------------------------------------------------------------------

def log(message):
    print("report: " + message, file=sys.stderr, flush=True)


def run_benchmarks(bench, json_path, repetitions, min_time, bench_filter):
    command = [bench, "--benchmark_out=" + json_path, "--benchmark_out_format=json",
               "--benchmark_repetitions=%d" % repetitions, "--benchmark_enable_random_interleaving=true",
               "--benchmark_min_time=%g" % min_time, "--benchmark_counters_tabular=false"]
    if bench_filter:
        command.append("--benchmark_filter=" + bench_filter)
    log("running " + " ".join(command))
    started = time.monotonic()
    # the console table goes to stderr, so that progress is visible and stdout stays clean
    subprocess.run(command, check=True, stdout=sys.stderr)
    log("benchmarks took %.0f s" % (time.monotonic() - started))


def measure_generation(mechgen, model_file, runs):
    """Wall time, CPU time and peak RSS of `mechgen generate MODEL -o <scratch>` (medians)."""
    time_v = "/usr/bin/time" if os.access("/usr/bin/time", os.X_OK) else None
    samples = []
    produced = None
    for _ in range(runs):
        scratch = tempfile.mkdtemp(prefix="mechgen-gen-")
        command = [mechgen, "generate", model_file, "-o", scratch]
        try:
            if time_v:
                stats = os.path.join(scratch, "time-v.txt")
                result = subprocess.run([time_v, "-v", "-o", stats] + command, capture_output=True, text=True)
                if result.returncode != 0:
                    raise RuntimeError(result.stderr.strip()[-500:])
                wall = cpu = rss = None
                for line in open(stats, encoding="utf-8").read().splitlines():
                    line = line.strip()
                    if line.startswith("Elapsed (wall clock) time"):
                        wall = parse_clock(line.rsplit(" ", 1)[1])
                    elif line.startswith("User time (seconds):"):
                        cpu = (cpu or 0) + float(line.split(":")[1])
                    elif line.startswith("System time (seconds):"):
                        cpu = (cpu or 0) + float(line.split(":")[1])
                    elif line.startswith("Maximum resident set size (kbytes):"):
                        rss = int(line.split(":")[1]) * 1024
                how = "/usr/bin/time -v"
            else:  # python's resource accounting of that one child
                started = time.monotonic()
                child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                _, status, usage = os.wait4(child.pid, 0)
                wall = time.monotonic() - started
                if status != 0:
                    raise RuntimeError(child.stderr.read().decode()[-500:])
                cpu = usage.ru_utime + usage.ru_stime
                rss = usage.ru_maxrss * 1024  # kilobytes on Linux
                how = "os.wait4 rusage"
            samples.append((wall, cpu, rss))
            folders = [d for d in os.listdir(scratch) if os.path.isdir(os.path.join(scratch, d))]
            if len(folders) == 1 and produced is None:
                produced = (folders[0], snapshot(os.path.join(scratch, folders[0])))
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
    walls = [s[0] for s in samples]
    return {
        "wall": statistics.median(walls), "wall_min": min(walls), "wall_max": max(walls),
        "cpu": statistics.median(s[1] for s in samples), "rss": statistics.median(s[2] for s in samples),
        "runs": runs, "how": how, "produced": produced,
    }


def parse_clock(text):
    parts = [float(p) for p in text.split(":")]
    seconds = 0.0
    for p in parts:
        seconds = seconds * 60 + p
    return seconds


def snapshot(folder):
    files = {}
    for path in sorted(glob.glob(os.path.join(folder, "*"))):
        with open(path, "rb") as f:
            files[os.path.basename(path)] = f.read()
    return files


def run_check(mechgen, model_file):
    """Per kernel: (in, out, ops before, ops after, add, mul, div, sqrt, trig) from `mechgen check`."""
    result = subprocess.run([mechgen, "check", model_file], capture_output=True, text=True)
    counts = {}
    pattern = re.compile(r"^\s+(\w+)\s+(\d+)\s+(\d+)\s+(\d+)\s+→\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s+(\d+)\s")
    for line in result.stdout.splitlines():
        m = pattern.match(line)
        if m:
            v = [int(x) for x in m.groups()[1:]]
            counts[m.group(1)] = {"in": v[0], "out": v[1], "before": v[2], "after": v[3],
                                  "add": v[4], "mul": v[5], "div": v[6], "sqrt": v[7], "trig": v[8]}
    return counts, result.returncode


# ------------------------------------------------------------------------------------------------
# Reading sources
# ------------------------------------------------------------------------------------------------

OPS_RE = r"(\d+) add, (\d+) mul, (\d+) div, (\d+) sqrt, (\d+) trig"


def ops_tuple(m, first=1):
    return tuple(int(m.group(first + i)) for i in range(5))  # add mul div sqrt trig


def emitted_header_facts(path):
    """Op counts the header states, branches, and the ops of parameter-only temporaries."""
    facts = {"per_call": None, "per_iteration": None, "once": None, "branches": None, "parameter_ops": None,
             "linear_solves": 0}
    if not os.path.exists(path):
        return facts
    text = open(path, encoding="utf-8").read()
    m = re.search(r"^// Operations: " + OPS_RE, text, re.M)
    if m:
        facts["per_call"] = ops_tuple(m)
    m = re.search(r"^// Operations per Newton iteration: " + OPS_RE, text, re.M)
    if m:
        facts["per_iteration"] = ops_tuple(m)
    m = re.search(r"^// Then, once: " + OPS_RE, text, re.M)
    if m:
        facts["once"] = ops_tuple(m)
    facts["branches"] = len(re.findall(r"^\s*if \(", text, re.M))
    # linear systems: by the elimination planned at generation time (the general solve,
    # solve_linear, only as its fallback) or by the general solve alone
    facts["planned_solves"] = len(re.findall(r"// by the planned elimination", text))
    facts["linear_solves"] = len(re.findall(r"solve_linear<", text)) - len(re.findall(r"// a planned pivot", text))
    facts["parameter_ops"] = parameter_only_ops(text)
    m = re.search(r"^// Before the iterations, once: " + OPS_RE, text, re.M)
    facts["loop_invariant_ops"] = ops_tuple(m) if m else None  # hoisted out of the Newton loop
    return facts


def solves_text(facts):
    planned, general = facts.get("planned_solves") or 0, facts.get("linear_solves") or 0
    parts = []
    if planned:
        parts.append("%d linear solve%s by an elimination planned at generation time (static pivots, checked at "
                     "run time; mechgen/linear_solve.hpp only as the fallback)" % (planned, "s" if planned != 1 else ""))
    if general:
        parts.append("%d run-time linear solve%s (fixed-size elimination, mechgen/linear_solve.hpp)" %
                     (general, "s" if general != 1 else ""))
    return " and ".join(parts)


def count_ops(expression):
    """add, mul, div, sqrt, trig in one emitted right-hand side (binary operators only)."""
    e = re.sub(r"(?<![\w.])\d+\.?\d*(?:[eE][-+]?\d+)?f?", "0", expression)  # literals, exponents included
    add = mul = div = 0
    previous = ""
    for ch in e:
        if ch in "+-" and (previous.isalnum() or previous in "_)]"):
            add += 1
        elif ch == "*":
            mul += 1
        elif ch == "/":
            div += 1
        if not ch.isspace():
            previous = ch
    trig = len(re.findall(r"\b(?:sin|cos|tan|asin|acos|atan|atan2)\(", e))
    return add, mul, div, len(re.findall(r"\bsqrt\(", e)), trig


def parameter_only_ops(text, varying=r"\b(in|u|at|warm_start)\["):
    """Ops on temporaries that depend on parameters and constants only (what a hand-written kernel
    computes once, like Klipper's invariants, and a baked kernel folds). Heuristic on the emitted
    format `const T t7 = expr;`: a temporary varies if its expression reads a varying array
    (by default every input: in[...], u[...]) or names a temporary that varies. With
    varying=r"\bu\[" on a Newton step it gives the ops that do not change between iterations."""
    total = [0, 0, 0, 0, 0]
    dependent = set()
    for m in re.finditer(r"^\s*const T (\w+) = (.*);", text, re.M):
        name, expression = m.group(1), m.group(2)
        if re.search(varying, expression):
            dependent.add(name)
            continue
        if re.search(r"::mechgen::constant<", expression):
            continue  # a pooled constant, no run-time work
        names = set(re.findall(r"(?<![\w.])([A-Za-z_]\w*)", expression)) - {"T", "std", "sqrt", "p"}
        if names & dependent:
            dependent.add(name)
            continue
        for i, c in enumerate(count_ops(expression)):
            total[i] += c
    return tuple(total)


def handwritten_facts(path):
    """Per function: op counts from the header's table, and `if` count in its body."""
    facts = {}
    if not os.path.exists(path):
        return facts
    text = open(path, encoding="utf-8").read()
    for m in re.finditer(r"^//\s+(\w+)\s+(\d+) add,\s+(\d+) mul,\s+(\d+) div,\s+(\d+) sqrt(?:,\s+(\d+) trig)?",
                         text, re.M):
        facts[m.group(1)] = {"ops": tuple(int(m.group(i)) for i in range(2, 6)) + (int(m.group(6) or 0),),
                             "branches": None}
    for name in facts:
        m = re.search(r"\bbool " + name + r"\([^)]*\)\s*\{", text)
        if not m:
            continue
        depth, i = 1, m.end()
        while i < len(text) and depth:
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            i += 1
        facts[name]["branches"] = len(re.findall(r"\bif \(", text[m.end():i]))
    return facts


def cpu_note():
    info = {}
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if ":" in line:
                    key, value = (s.strip() for s in line.split(":", 1))
                    info.setdefault(key, value)
    except OSError:
        pass
    flags = set(info.get("flags", "").split())
    return {
        "model": info.get("model name", "unknown"),
        "mhz": info.get("cpu MHz"),
        "cache": info.get("cache size"),
        "logical": os.cpu_count(),
        "simd": [f for f in ("sse4_2", "avx", "avx2", "fma", "avx512f") if f in flags],
        "hypervisor": "hypervisor" in flags,
    }


# ------------------------------------------------------------------------------------------------
# Results
# ------------------------------------------------------------------------------------------------

def load_results(json_path):
    data = json.load(open(json_path, encoding="utf-8"))
    runs, errors, counters, labels = {}, {}, {}, {}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        name = b["run_name"]
        parts = name.split("/")
        if len(parts) < 3:
            continue
        key = tuple(parts[:3])
        if b.get("error_occurred"):
            errors[key] = b.get("error_message", "error")
            continue
        if "label" in b:
            labels[key] = b["label"]
        if "per_call" in b:
            runs.setdefault(key, []).append(b["per_call"] * 1e9)
            counters.setdefault(key, {})["max_rel_diff"] = b.get("max_rel_diff")
        for counter in ("iterations",):
            if counter in b and parts[1] == "newton":
                counters.setdefault(key, {})[counter] = b[counter]
    medians = {k: statistics.median(v) for k, v in runs.items()}
    return data["context"], runs, medians, errors, counters, labels


def fmt_ns(ns):
    if ns is None:
        return "–"
    if ns < 10:
        return "%.2f" % ns
    if ns < 100:
        return "%.1f" % ns
    return "{:,.0f}".format(ns)


def fmt_ratio(r):
    if r is None:
        return ""
    if r < 10:
        return "%.2f×" % r
    return "%.0f×" % r


def fmt_ops(ops):
    if not ops:
        return "–"
    add, mul, div, sqrt, trig = (tuple(ops) + (0,) * 5)[:5]
    text = "%d+ %d× %d÷ %d√" % (add, mul, div, sqrt)
    return text + (" %d trig" % trig if trig else "")


def total(ops):
    return sum(ops) if ops else 0


def kernel_sort_key(kernel):
    return (KERNEL_ORDER.index(kernel), kernel) if kernel in KERNEL_ORDER else (len(KERNEL_ORDER), kernel)


def header_of(model, kernel, labels):
    label = labels.get((model, kernel, "emitted_double"), "")
    m = re.match(r"(generated/\S+\.hpp)", label)
    return os.path.join(ROOT, m.group(1)) if m else os.path.join(ROOT, "generated", model, kernel + ".hpp")


def write_report(args, context, runs, medians, errors, counters, labels, generation, checks, cpu):
    FASTEST.clear()
    FASTEST.update({k: min(v) for k, v in runs.items()})
    benchmarked = {k[0] for k in list(medians) + list(errors) if k[0] != "harness"}
    models = sorted(benchmarked | set(generation) | set(checks))
    out = []
    w = out.append
    now = context.get("date") or datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    w("# Performance")
    w("")
    w("Written by `scripts/bench/report.sh` (which builds Release and runs `scripts/bench/report.py`) "
      "on %s; do not edit by hand, rerun it. Every number below comes from one run of `mechgen_bench` "
      "(bench/): the median CPU time per call over %d repetitions, each timing batches of %s states "
      "for at least %g s, benchmarks interleaved in random order. Ratios are taken within this run." %
      (now, args.repetitions, context.get("mechgen_batch_size", "?"), args.min_time))
    w("")

    # ---- targets
    verdicts = {"closed form": [], "generic_numeric": [], "reference": []}
    w("## Issue 6's targets in this run")
    w("")
    w("Measured = ratio of the medians; the next column is the same ratio of the fastest repetitions, "
      "a check on how much the verdict depends on the noise of this machine.")
    w("")
    w("| target | measured | fastest runs | limit | met? |")
    w("|---|---|---|---|---|")
    fastest = lambda key: min(runs[key]) if key in runs else None
    why_notes = []
    for model, kernel, hand, limit, what in CLOSED_FORM_TARGETS:
        if model not in models:
            continue
        e = medians.get((model, kernel, "emitted_double"))
        h = medians.get((model, kernel, hand))
        if e is None or h is None:
            w("| %s | not measured (%s) | | ≤ %.2f× | – |" % (what, errors.get((model, kernel, "emitted_double"), "missing"), limit))
            continue
        ratio = e / h
        met = ratio <= limit
        if not what.startswith("(by analogy"):
            verdicts["closed form"].append(met)
        detail = "%s / %s ns = **%.2f×**" % (fmt_ns(e), fmt_ns(h), ratio)
        verdict = "yes" if met else "**no**: %.0f%% over the limit" % ((ratio / limit - 1) * 100)
        w("| %s | %s | %.2f× | ≤ %.2f× | %s |" % (what, detail, fastest((model, kernel, "emitted_double")) /
                                                  fastest((model, kernel, hand)), limit, verdict))
        why_notes.append(closed_form_why(model, kernel, hand, ratio, limit, medians, counters, labels, met))
    scale_rows = []
    for model in models:
        for kernel in DYNAMICS_KERNELS:
            e = medians.get((model, kernel, "emitted_double"))
            if e is None:
                continue
            for base in ("generic_numeric", "reference"):
                b = medians.get((model, kernel, base))
                if b is None:
                    continue
                ratio = b / e
                fastest_ratio = fmt_ratio(fastest((model, kernel, base)) / fastest((model, kernel, "emitted_double")))
                if base == "reference":
                    scale_rows.append("| `%s` `%s` | %s / %s ns = **%s** | %s | %s |" %
                                      (model, kernel, fmt_ns(b), fmt_ns(e), fmt_ratio(ratio), fastest_ratio,
                                       labels.get((model, kernel, "reference"), "")))
                    continue
                met = ratio >= DYNAMICS_FACTOR
                verdicts[base].append(met)
                verdict = "yes" if met else "**no**: %.1f× short (needs %.0f×)" % (DYNAMICS_FACTOR / ratio, DYNAMICS_FACTOR)
                w("| `%s` `%s` ≥ %.0f× faster than the %s | %s / %s ns = **%s** | %s | ≥ %.0f× | %s |" %
                  (model, kernel, DYNAMICS_FACTOR, VARIANT_TITLE[base], fmt_ns(b), fmt_ns(e), fmt_ratio(ratio),
                   fastest_ratio, DYNAMICS_FACTOR, verdict))
                if not met:
                    why_notes.append(dynamics_why(model, kernel, base, ratio, medians, counters, labels))
    w("")
    w("Met in this run: issue 6's closed-form ratios %d of %d; dynamics kernels ≥ %.0f× faster than the generic "
      "numeric path %d of %d." %
      (sum(verdicts["closed form"]), len(verdicts["closed form"]), DYNAMICS_FACTOR,
       sum(verdicts["generic_numeric"]), len(verdicts["generic_numeric"])))
    w("")
    if scale_rows:
        w("For scale, not a target: the same dynamics kernels against the references of tests/reference. Those "
          "are not generic numerics but the papers' closed forms coded by hand with fixed-size Eigen (small LU "
          "solves where the formulas have them): the same kind of straight-line arithmetic as the emitted "
          "kernels, so the ratio says how much the optimiser saves over careful hand-coding, and 20× would "
          "mean doing a twentieth of their work.")
        w("")
        w("| kernel | reference / emitted | fastest runs | the reference computes |")
        w("|---|---|---|---|")
        for row in scale_rows:
            w(row)
        w("")
    write_issue14_targets(w, medians, runs, errors)
    w("## Batch kernels: throughput")
    w("")
    for title, b in context.get("batch", []):
        if b:
            write_batch_table(w, title, b, "portable" not in title)
        else:
            w("### %s" % title)
            w("")
            w("Not measured: the binary was not built, or this CPU lacks its vector ISA.")
            w("")
    if why_notes:
        w("### Why, target by target")
        w("")
        for note in why_notes:
            w(note)
            w("")

    # ---- per model
    harness = medians.get(("harness", "copy", "double"))
    for model in models:
        w("## %s" % model)
        w("")
        kernels = sorted({k[1] for k in list(medians) + list(errors) if k[0] == model and k[1] != "newton"},
                         key=kernel_sort_key)
        if not kernels:
            w("No benchmarks for this model in this run (bench/%s/bench_%s.cpp does not exist or was filtered "
              "out; bench/README.md says how to add one). Its generation and operation counts:" % (model, model))
            w("")
            write_generation(w, model, checks, generation)
            continue
        variants = [v for v in VARIANT_ORDER if any((model, k, v) in medians or (model, k, v) in errors for k in kernels)]
        variants += sorted({k[2] for k in medians if k[0] == model and k[1] != "newton"} - set(variants))
        w("Nanoseconds per call (median) and, in parentheses, the ratio to the emitted double kernel "
          "(above 1: slower than emitted). Emitted op counts are the header's (`+ × ÷ √`); a Newton "
          "kernel shows its count per iteration (`/it`) and the once-only part.")
        w("")
        w("| kernel | " + " | ".join(VARIANT_TITLE.get(v, v) for v in variants) + " | emitted ops | hand-written ops |")
        w("|---|" + "---|" * len(variants) + "---|---|")
        hand_facts = handwritten_facts(os.path.join(ROOT, "bench", "handwritten", model + "_handwritten.hpp"))
        for kernel in kernels:
            base = medians.get((model, kernel, "emitted_double"))
            cells = []
            for v in variants:
                key = (model, kernel, v)
                if key in errors:
                    cells.append("error")
                elif key in medians:
                    r = medians[key] / base if base and v != "emitted_double" else None
                    cells.append(fmt_ns(medians[key]) + (" (%s)" % fmt_ratio(r) if r else ""))
                else:
                    cells.append("")
            facts = emitted_header_facts(header_of(model, kernel, labels))
            hand_name = kernel[:-5] if kernel.endswith("_warm") else kernel
            hand = hand_facts.get(hand_name, {}).get("ops") if any((model, kernel, v) in medians for v in
                                                                   ("handwritten_double", "handwritten_float")) else None
            w("| `%s` | %s | %s | %s |" % (kernel, " | ".join(cells), emitted_ops_text(facts), fmt_ops(hand)))
        w("")
        newton = [(k[2], counters[k].get("iterations")) for k in sorted(counters) if k[0] == model and k[1] == "newton"]
        if newton:
            w("Newton iterations per call of the direct kinematics (mean over the batch; counted on the "
              "generic path, whose iterates are the emitted kernel's: same start, exact Jacobian up to "
              "rounding, same stopping rule: a step within the tolerance, or a next step predicted below "
              "rounding, runtime/mechgen/newton.hpp): " +
              ", ".join("%s %.2f" % (name.replace("_", " "), it) for name, it in newton if it is not None) + ".")
            w("")
        if harness:
            w("The harness alone (batch loop, barriers, loads and stores, no arithmetic) takes %s ns per call; "
              "it is included in every number above." % fmt_ns(harness))
            w("")
        # what the variants are
        w("What each variant computes (from the same inputs as the emitted kernel):")
        w("")
        others = [v for v in variants if not v.startswith("emitted")]
        w("| kernel | " + " | ".join(VARIANT_TITLE.get(v, v) for v in others) + " |")
        w("|---|" + "---|" * len(others))
        for kernel in kernels:
            w("| `%s` | %s |" % (kernel, " | ".join(labels.get((model, kernel, v), "") for v in others)))
        w("")
        write_generation(w, model, checks, generation)

    # ---- method and machine
    w("## How it is measured")
    w("")
    w("- One binary, `mechgen_bench`; each model has a fixture (bench/<model>/fixture.hpp) that draws "
      "%s seeded random consistent states (seed %s) and sets every variant's parameters from the emitted "
      "`Params<double>` defaults. One benchmark iteration calls the variant once per state." %
      (context.get("mechgen_batch_size", "?"), context.get("mechgen_seed", "?")))
    w("- Before every call the parameters (or invariants, or numeric model) go through "
      "`benchmark::DoNotOptimize`, whose memory clobber stops the compiler from hoisting what a call "
      "derives from the parameters out of the batch loop and from dropping or merging calls; "
      "`ClobberMemory` closes each iteration. Each call therefore pays its full cost, as in firmware; "
      "the CPU may still overlap consecutive independent calls, alike for every variant.")
    w("- Every variant gets exactly the emitted kernel's inputs and derives the rest itself (e.g. the "
      "reference inverse velocity runs its own inverse kinematics). After timing, every output is "
      "compared with the emitted double kernel's (norm-wise relative; double code 1e-9, finite "
      "differences 1e-6, float 1e-3); a failed status or a larger difference makes the benchmark an "
      "error instead of a number. The largest differences are in the appendix.")
    w("- The generic numeric path (bench/generic/numeric_mechanism.hpp) knows only the geometry as "
      "functions — the closure Γ(q) and the point masses' positions: Γ_q and the points' Jacobians by "
      "central differences (step 1e-6), γ and J̇q̇ by second differences along q̇ (step 1e-4 s), "
      "Newton with Eigen's PartialPivLU (same tolerance as the model), M = Σ m JᵀJ, "
      "h = Σ m Jᵀ J̇q̇, ∂U/∂q = −Σ m Jᵀ g, and the partitioned solve of docs/architecture.md. Fixed-size Eigen, no heap.")
    w("- Times are CPU time (`per_call` counter), so time stolen by other processes is not counted, "
      "but a busy sibling hyper-thread still slows the arithmetic; the spread column of the appendix "
      "shows how stable each number was.")
    w("")
    w("## Machine")
    w("")
    load = context.get("load_avg")
    flags = context.get("mechgen_cxx_flags", "")
    target = ("The kernels are compiled for the default x86-64 target (no `-march`), so neither FMA nor AVX "
              "is used." if "-march" not in flags else "The kernels are compiled with `%s`." % flags)
    w("- CPU: %s, %s logical CPUs%s, %s MHz (benchmark library: %s MHz), cache %s; SIMD available: %s. %s" %
      (cpu["model"], cpu["logical"], " (virtual machine)" if cpu["hypervisor"] else "", cpu["mhz"],
       context.get("mhz_per_cpu"), cpu["cache"], ", ".join(cpu["simd"]) or "none listed", target))
    w("- Compiler: %s, flags `%s`; Google Benchmark library built as `%s` (Debian's package; it only "
      "affects the library's own bookkeeping outside the timed loop)." %
      (context.get("mechgen_compiler"), context.get("mechgen_cxx_flags"), context.get("library_build_type")))
    if load:
        w("- Load average when the run started: %s (on %s CPUs)." % (", ".join("%.2f" % x for x in load),
                                                                    context.get("num_cpus")))
    w("")

    # ---- appendix
    w("## Appendix: every benchmark")
    w("")
    w("| benchmark | median ns | min | max | spread | max rel. diff to emitted double |")
    w("|---|---|---|---|---|---|")
    for key in sorted(set(runs) | set(errors), key=lambda k: (k[0], kernel_sort_key(k[1]), k[2])):
        name = "/".join(key)
        if key in errors:
            w("| `%s` | error: %s | | | | |" % (name, errors[key]))
            continue
        values = runs[key]
        med = statistics.median(values)
        spread = (max(values) - min(values)) / med if med else 0
        diff = counters.get(key, {}).get("max_rel_diff")
        w("| `%s` | %s | %s | %s | %.0f%% | %s |" % (name, fmt_ns(med), fmt_ns(min(values)), fmt_ns(max(values)),
                                                  spread * 100, "%.1e" % diff if diff is not None else ""))
    w("")
    return "\n".join(out)


def write_issue14_targets(w, medians, runs, errors):
    """Issue 14's ratios: the emitted kernels through the template and the C ABI against SymPy's
    and the hand-written code (the peers are the bench's own variants; the C ABI is called out of
    line, the hand-written code inlined, SymPy's kernel out of line from its own translation unit)."""
    w("## Issue 14's targets in this run")
    w("")
    w("The same ratios of medians (and of the fastest repetitions) for issue 14. \"C ABI\" is "
      "`mechgen_<model>_<kernel>_d`, called out of line as firmware and FFI call it; the SymPy kernel is "
      "out of line too (bench/sympy), the hand-written code is inlined. \"prepared\" is the kernels' prepared "
      "form (`prepare_<kernel>` once for the parameters, then the kernel reading those values; C ABI "
      "`_prepare_d` / `_prepared_d`), the counterpart of the hand-written code's invariants, which it also "
      "computes once. The batch throughput is in its own table below (bench/batch).")
    w("")
    w("| target | measured | fastest runs | limit | met? |")
    w("|---|---|---|---|---|")
    met_count = 0
    rows = 0
    for model, kernel, variant, peer, limit, what in ISSUE14_TARGETS:
        e = medians.get((model, kernel, variant))
        h = medians.get((model, kernel, peer))
        if e is None or h is None:
            w("| %s | not measured (%s) | | ≤ %.2f× | – |" % (what, errors.get((model, kernel, variant), "missing"), limit))
            continue
        rows += 1
        ratio = e / h
        met = ratio <= limit
        met_count += met
        verdict = "yes" if met else "**no**: %.0f%% over the limit" % ((ratio / limit - 1) * 100)
        w("| %s | %s / %s ns = **%.2f×** | %.2f× | ≤ %.2f× | %s |" %
          (what, fmt_ns(e), fmt_ns(h), ratio, min(runs[(model, kernel, variant)]) / min(runs[(model, kernel, peer)]),
           limit, verdict))
    w("")
    w("Met in this run: %d of %d." % (met_count, rows))
    w("")


BATCH_VARIANTS = ["template_scalar", "template_batch", "template_lanes", "c_abi_scalar", "c_abi_batch"]
BATCH_TARGET = {"double": 3.0, "float": 5.0}  # issue 14: batch over scalar throughput, 1024 states


def run_batch_benchmarks(binary, repetitions, min_time):
    """Runs bench/batch's binary; returns (context, {(kernel, type, variant): [ns per state per run]})
    or None when it was not built or skipped itself (the CPU lacks its ISA)."""
    if not binary or not os.access(binary, os.X_OK):
        return None
    log("running %s" % os.path.relpath(binary, ROOT))
    done = subprocess.run([binary, "--benchmark_format=json", "--benchmark_repetitions=%d" % repetitions,
                           "--benchmark_min_time=%g" % min_time, "--benchmark_enable_random_interleaving=true"],
                          capture_output=True, text=True, check=False)
    if done.returncode != 0 or not done.stdout.lstrip().startswith("{"):
        log("%s: %s" % (binary, (done.stdout + done.stderr).strip()[:200]))
        return None
    data = json.loads(done.stdout)
    per_state = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type") != "iteration" or "items_per_second" not in b:
            continue
        kernel, scalar, variant = b["name"].split("/")[:3]
        per_state.setdefault((kernel, scalar, variant), []).append(1e9 / b["items_per_second"])
    return data.get("context", {}), per_state


def write_batch_table(w, title, batch, with_target):
    """The batch throughput table of one bench/batch binary (issue 14's targets are for the build
    for the vector ISA; the portable build is shown for scale)."""
    context, per_state = batch
    median = lambda v: sorted(v)[len(v) // 2]
    w("### %s" % title)
    w("")
    w("Built with `%s`; lanes: %s double, %s float; %s states a call. Time per state (median of the "
      "repetitions), and throughput of the batch over the scalar kernel in a loop; \"lanes alone\" is "
      "the kernel on data already laid out by lane (no rows-to-lanes copy)." %
      ((context.get("mechgen_batch_flags") or "").strip() or "default flags", context.get("mechgen_lanes_double", "?"),
       context.get("mechgen_lanes_float", "?"), context.get("mechgen_states", "?")))
    w("")
    w("| kernel | type | template: scalar / batch [ns] | template batch ÷ scalar | C ABI: scalar / batch [ns] "
      "| C ABI batch ÷ scalar | lanes alone | target |")
    w("|---|---|---|---|---|---|---|---|")
    for kernel in ("inverse_kinematics", "inverse_dynamics_task"):
        for scalar in ("double", "float"):
            m = {v: per_state.get((kernel, scalar, v)) for v in BATCH_VARIANTS}
            if any(x is None for x in m.values()):
                continue
            m = {v: median(x) for v, x in m.items()}
            limit = BATCH_TARGET[scalar]
            t = m["template_scalar"] / m["template_batch"]
            c = m["c_abi_scalar"] / m["c_abi_batch"]
            alone = m["template_scalar"] / m["template_lanes"]
            if with_target:
                mark = lambda r: "**%.2f×**%s" % (r, "" if r >= limit else " (no)")
                target = "≥ %.0f×" % limit
            else:
                mark = lambda r: "%.2f×" % r
                target = "– (portable)"
            w("| `%s` | %s | %.2f / %.2f | %s | %.2f / %.2f | %s | %.2f× | %s |" %
              (kernel, scalar, m["template_scalar"], m["template_batch"], mark(t), m["c_abi_scalar"],
               m["c_abi_batch"], mark(c), alone, target))
    w("")


def write_generation(w, model, checks, generation):
    """Op counts before/after optimisation and the generation's time and memory for one model."""
    check = checks.get(model)
    if check:
        counts, rc = check
        w("Operation counts before and after optimisation (`mechgen check`, all ops; a Newton kernel "
          "counts one step plus its once-only part):")
        w("")
        w("| kernel | before | after | reduction | after: + × ÷ √ trig |")
        w("|---|---|---|---|---|")
        for kernel in sorted(counts, key=kernel_sort_key):
            c = counts[kernel]
            reduction = c["before"] / c["after"] if c["after"] else 0
            w("| `%s` | %d | %d | %.1f× | %d %d %d %d %d |" % (kernel, c["before"], c["after"], reduction,
                                                             c["add"], c["mul"], c["div"], c["sqrt"], c["trig"]))
        if rc != 0:
            w("")
            w("`mechgen check` exited with status %d in this run." % rc)
        w("")
    gen = generation.get(model)
    if gen:
        identical = "not compared"
        produced = gen.get("produced")
        committed = os.path.join(ROOT, "generated", produced[0]) if produced else None
        if produced and os.path.isdir(committed):
            identical = ("byte-identical to the committed generated/%s/" % produced[0]
                         if snapshot(committed) == produced[1]
                         else "**differs** from the committed generated/%s/ (the kernels benchmarked here "
                              "are the committed ones)" % produced[0])
        w("Generation (`mechgen generate %s -o <scratch>`, %d runs, %s): **%.2f s** wall (%.2f–%.2f s), "
          "%.2f s CPU, peak memory **%.0f MiB**. Output %s." %
          (gen["file"], gen["runs"], gen["how"], gen["wall"], gen["wall_min"], gen["wall_max"], gen["cpu"],
           gen["rss"] / 2 ** 20, identical))
        w("")


def emitted_ops_text(facts):
    if facts["per_call"]:
        text = fmt_ops(facts["per_call"])
    elif facts["per_iteration"]:
        text = fmt_ops(facts["per_iteration"]) + " /it"
        if facts["once"]:
            text += " + " + fmt_ops(facts["once"])
    else:
        return "–"
    return text


# Fastest repetition of every benchmark (set by write_report). Differences of two timings (the
# per-iteration slopes below) use these: on a busy machine a median may sit in a contended mode.
FASTEST = {}


def newton_step_ns(model, variant, medians, counters):
    """Time of one Newton iteration of the direct kinematics: the slope between the fastest cold
    and warm-started forward_kinematics runs, which differ only in the number of iterations when
    the model's guess is cheap. None when the cold start iterates less than the warm one: its
    guess is then the costly part (CaPaMan's closed form), and the slope would measure that."""
    cold = FASTEST.get((model, "forward_kinematics", variant))
    warm = FASTEST.get((model, "forward_kinematics_warm", variant))
    it_cold = counters.get((model, "newton", "from_guess"), {}).get("iterations")
    it_warm = counters.get((model, "newton", "from_warm_start"), {}).get("iterations")
    if not (cold and warm and it_cold and it_warm) or it_cold - it_warm < 0.5:
        return None
    return (cold - warm) / (it_cold - it_warm)


def one_iteration(model, kernel, counters):
    """Whether the direct kinematics of this (cold or warm) kernel takes one Newton iteration per call."""
    start = "from_warm_start" if kernel.endswith("_warm") else "from_guess"
    iterations = counters.get((model, "newton", start), {}).get("iterations")
    return iterations is not None and iterations <= 1.05


def closed_form_why(model, kernel, hand, ratio, limit, medians, counters, labels, met):
    facts = emitted_header_facts(header_of(model, kernel, labels))
    hand_name = kernel[:-5] if kernel.endswith("_warm") else kernel
    hf = handwritten_facts(os.path.join(ROOT, "bench", "handwritten", model + "_handwritten.hpp")).get(hand_name, {})
    hops = hf.get("ops")
    status = "met" if met else "missed by %.0f%% (%.2f× against ≤ %.2f×)" % ((ratio / limit - 1) * 100, ratio, limit)
    lines = ["**`%s` `%s` vs %s — %s.**" % (model, kernel, VARIANT_TITLE[hand], status)]
    if facts["per_call"]:
        e = facts["per_call"]
        p = facts["parameter_ops"]
        lines.append("Emitted: %s = %d ops, of which %s on parameters alone (the hand-written code computes those "
                     "once, in its invariants; `mechgen generate --bake` folds them), and %d `if` statements "
                     "(status checks, including the finiteness check of the outputs)." %
                     (fmt_ops(e), total(e), fmt_ops(p) if p else "n/a", facts["branches"]))
    elif facts["per_iteration"]:
        it = facts["per_iteration"]
        warm = kernel.endswith("_warm")
        iterations = counters.get((model, "newton", "from_warm_start" if warm else "from_guess"), {}).get("iterations")
        lines.append("Emitted: Newton on the closure, %s = %d ops per iteration%s with divisions on the critical "
                     "path, %s iterations per call (mean) → about %s ops, every iteration depending on the last; "
                     "%d `if` statements in the kernel, plus the loop's convergence test." %
                     (fmt_ops(it), total(it),
                      " and " + solves_text(facts) if solves_text(facts) else "",
                      "%.2f" % iterations if iterations else "?",
                      "%.0f" % (total(it) * iterations) if iterations else "?", facts["branches"]))
        if iterations:
            lines.append("The stopping rule (a step within the tolerance, or a contracting step after which the "
                         "quadratic-convergence estimate of the next is below rounding) spends no iteration on "
                         "only confirming convergence once the estimate applies.")
        inv = facts.get("loop_invariant_ops")
        if inv and total(inv):
            lines.append("What the step needs from the inputs alone, %s = %d ops (%s), is computed once, before "
                         "the iterations." %
                         (fmt_ops(inv), total(inv),
                          "including %d trig calls of the actuated coordinates" % inv[4] if inv[4] else
                          "as the hand-written code keeps its invariants"))
        step = newton_step_ns(model, "emitted_double", medians, counters)
        h_ns = medians.get((model, kernel, hand))
        if step and h_ns:
            lines.append("One iteration costs about %s ns (slope between the fastest cold and warm-started runs), "
                         "%s the closed form's whole call%s." %
                         (fmt_ns(step), fmt_ratio(step / h_ns),
                          ": no start and no stopping rule can bring a Newton kernel within %.2f×" % limit
                          if step / h_ns > limit else ""))
    if hops:
        lines.append("Hand-written: %s = %d ops, straight-line, %s `if` statement(s) in its source." %
                     (fmt_ops(hops), total(hops), hf.get("branches", "?")))
    e_ns = medians.get((model, kernel, "emitted_double"))
    h_ns = medians.get((model, kernel, hand))
    if not met and facts["per_iteration"]:
        step = newton_step_ns(model, "emitted_double", medians, counters)
        if step and h_ns and step / h_ns > limit:
            lines.append("Only a closed form for the direct kinematics, as the hand-written code is, meets this "
                         "target; a better start only narrows the gap.")
        elif one_iteration(model, kernel, counters):
            lines.append("Newton already stops after its first iteration (the model's initial guess is exact): "
                         "what remains is the guess itself, that iteration, and the cold start's checks of the "
                         "assembly mode (the guess and det Γ_dep at home, det Γ_dep at the solution: "
                         "solve_in_home_assembly, runtime/mechgen/newton.hpp).")
        else:
            lines.append("Closing the gap needs fewer iterations, not a cheaper step: a closed form for the "
                         "direct kinematics, or a better start.")
    elif e_ns and h_ns:
        lines.append("Measured: %s ns against %s ns, a difference of %s ns per call." %
                     (fmt_ns(e_ns), fmt_ns(h_ns), fmt_ns(abs(e_ns - h_ns))))
    ef = medians.get((model, kernel, "emitted_float"))
    hf_ns = medians.get((model, kernel, hand.replace("_double", "_float")))
    if ef and hf_ns:
        lines.append("In float (not a target): %s ns against %s ns, %s." % (fmt_ns(ef), fmt_ns(hf_ns), fmt_ratio(ef / hf_ns)))
    return " ".join(lines)


def dynamics_why(model, kernel, base, ratio, medians, counters, labels):
    e = medians.get((model, kernel, "emitted_double"))
    lines = ["**`%s` `%s`: %s / emitted = %s, short of %.0f×.**" %
             (model, kernel, VARIANT_TITLE[base], fmt_ratio(ratio), DYNAMICS_FACTOR)]
    facts = emitted_header_facts(header_of(model, kernel, labels))
    if facts["per_iteration"]:
        warm = kernel.endswith("_warm")
        fk = medians.get((model, "forward_kinematics_warm" if warm else "forward_kinematics", "emitted_double"))
        iterations = counters.get((model, "newton", "from_warm_start" if warm else "from_guess"), {}).get("iterations")
        if fk and e:
            lines.append("The emitted kernel iterates: its Newton direct kinematics alone (the emitted "
                         "`forward_kinematics`, %s ns) is %.0f%% of its %s ns, and takes the same %s iterations "
                         "as the generic path's Newton, so that part is only as much faster as one fused emitted "
                         "step is than one finite-difference step plus LU." %
                         (fmt_ns(fk), 100 * fk / e, fmt_ns(e), "%.2f" % iterations if iterations else "?"))
            se = newton_step_ns(model, "emitted_double", medians, counters)
            sg = newton_step_ns(model, "generic_numeric", medians, counters)
            if se and sg:
                lines.append("Per iteration (slopes between the fastest cold and warm runs): emitted %s ns, generic "
                             "%s ns, %s; the rest of the kernel (fastest runs, the direct kinematics subtracted) "
                             "is %s faster than the generic path's rest." %
                             (fmt_ns(se), fmt_ns(sg), fmt_ratio(sg / se),
                              rest_ratio(model, kernel, medians, warm)))
            if one_iteration(model, kernel, counters):
                lines.append("Its direct kinematics already stops after one iteration on both paths (the model's "
                             "guess is exact): fewer iterations cannot move this ratio; a cheaper cold start or "
                             "straight-line part can.")
            else:
                lines.append("A closed-form direct kinematics in the generator, or fewer iterations, moves this "
                             "kernel's ratio towards that of its straight-line part.")
    elif base == "generic_numeric" and facts["per_call"]:
        ops = facts["per_call"]
        lines.append("The emitted kernel runs %s = %d ops%s%s, %s ns, i.e. %.2f ns per op; "
                     "the generic path needs %s ns for finite-difference Jacobians of %s and the assembled "
                     "solve." %
                     (fmt_ops(ops), total(ops),
                      ", with %d trig calls (libm, each worth tens of ops)" % ops[4] if ops[4] else "",
                      ", and " + solves_text(facts) if solves_text(facts) else "",
                      fmt_ns(e), e / max(total(ops), 1), fmt_ns(medians.get((model, kernel, base))),
                      "the closure and of every point"))
        lines.append("Closing the gap needs fewer operations in the emitted kernel.")
    return " ".join(lines)


def rest_ratio(model, kernel, medians, warm):
    """(generic − generic FK) / (emitted − emitted FK): the speed-up outside the direct kinematics."""
    fk_kernel = "forward_kinematics_warm" if warm else "forward_kinematics"
    try:
        g = FASTEST[(model, kernel, "generic_numeric")] - FASTEST[(model, fk_kernel, "generic_numeric")]
        e = FASTEST[(model, kernel, "emitted_double")] - FASTEST[(model, fk_kernel, "emitted_double")]
    except KeyError:
        return "?"
    return fmt_ratio(g / e) if e > 0 else "?"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    parser.add_argument("--bench", help="mechgen_bench (default: BUILD/bench/mechgen_bench)")
    parser.add_argument("--mechgen", help="mechgen (default: BUILD/generator/mechgen)")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "performance.md"))
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--min-time", type=float, default=0.2, help="seconds per repetition of a benchmark")
    parser.add_argument("--filter", default="", help="--benchmark_filter regex (for a quick look)")
    parser.add_argument("--json", help="reuse this JSON result instead of running the benchmarks")
    parser.add_argument("--keep-json", help="where to keep the raw JSON (default: BUILD/bench/results.json)")
    parser.add_argument("--generation-runs", type=int, default=3)
    parser.add_argument("--batch-bench", help="bench/batch's binary for the vector ISA "
                        "(default: BUILD/bench/mechgen_bench_batch)")
    args = parser.parse_args()

    bench = args.bench or os.path.join(args.build_dir, "bench", "mechgen_bench")
    mechgen = args.mechgen or os.path.join(args.build_dir, "generator", "mechgen")
    for path in ([bench] if not args.json else []) + [mechgen]:
        if not os.access(path, os.X_OK):
            sys.exit("report: %s not found; build first (scripts/bench/report.sh does)" % path)

    json_path = args.json or args.keep_json or os.path.join(os.path.dirname(bench), "results.json")
    if not args.json:
        run_benchmarks(bench, json_path, args.repetitions, args.min_time, args.filter)
    context, runs, medians, errors, counters, labels = load_results(json_path)
    batch_dir = os.path.dirname(bench)
    context["batch"] = [(title, run_batch_benchmarks(path, args.repetitions, args.min_time)) for title, path in (
        ("For the vector ISA (mechgen_bench_batch)", args.batch_bench or os.path.join(batch_dir, "mechgen_bench_batch")),
        ("For AVX-512 (mechgen_bench_batch_avx512)", os.path.join(batch_dir, "mechgen_bench_batch_avx512")),
        ("Portable build (mechgen_bench_batch_portable)", os.path.join(batch_dir, "mechgen_bench_batch_portable")))]

    generation, checks = {}, {}
    for model_file in sorted(glob.glob(os.path.join(ROOT, "models", "*.yaml"))):
        name = os.path.splitext(os.path.basename(model_file))[0]
        relative = os.path.relpath(model_file, ROOT)
        log("generating %s (%d runs) and checking it" % (relative, args.generation_runs))
        try:
            gen = measure_generation(mechgen, model_file, args.generation_runs)
            gen["file"] = relative
            generation[gen["produced"][0] if gen.get("produced") else name] = gen
        except (RuntimeError, OSError) as error:
            log("generation of %s failed: %s" % (relative, error))
        counts, rc = run_check(mechgen, model_file)
        if counts:
            checks[name] = (counts, rc)

    text = write_report(args, context, runs, medians, errors, counters, labels, generation, checks, cpu_note())
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write(text)
    log("wrote " + os.path.relpath(args.out, ROOT))


if __name__ == "__main__":
    main()
