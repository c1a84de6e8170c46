"""Cycle estimate from the instructions a kernel call really executed on QEMU (python3 stdlib only).

The static estimate of mechgen_elf.py counts each instruction of a kernel's own code once. That is
exact for straight-line code, but it counts a loop (the C ABI wrappers' copy loops, Newton's
iterations) once and library code (libm's sqrtf, soft-float double helpers) not at all. This
module runs the QEMU test image once more, one instruction per translation block
(`-singlestep -d exec,nochain`), with logging restricted (`-dfilter`) to the kernels and what they
reach; it cuts the trace into the timed calls of the runner's --icount mode (time_d/time_f: from
the calling BLX to the instruction after it) and prices every executed instruction with the same
Cortex-M4 TRM timings as the static estimate (mechgen_elf.TIMINGS_DOC), now knowing for each branch
whether it was taken (1 + P cycles) or not (1 cycle). Library code is priced like any other code.

Assumptions, on top of the TRM table: zero-wait-state memory (code in SRAM or a flash accelerator
that hits, e.g. the STM32F4's ART at 168 MHz), P = mechgen_elf.P_REFILL, no FPU or load-use
stalls beyond those in the table, an instruction skipped by an IT block priced as if executed.

Nothing here names a model or a kernel: windows are matched, in order, with the runner's
`T <model> <kernel> <d|f> <row> <ticks>` lines of the same run.
"""

import os
import re
import shutil
import subprocess
import tempfile
import threading
from collections import defaultdict

import mechgen_elf as me

_TRACE = re.compile(r"^Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]+)/")
_BRANCHES = ("b", "bl", "blx", "bx", "cbz", "cbnz", "tbb", "tbh")


def _ranges(img, roots):
    """Merged [start, end) address ranges of the functions reachable from roots (calls only)."""
    spans = []
    for r in roots:
        for n in img.reachable(r, include_refs=False):
            f = img.functions.get(n)
            if f is not None and f.size > 0:
                spans.append((f.addr, f.addr + f.size))
    spans.sort()
    merged = []
    for a, e in spans:
        if merged and a <= merged[-1][1] + 64:  # bridge small gaps (alignment, literal pools)
            merged[-1] = (merged[-1][0], max(merged[-1][1], e))
        else:
            merged.append((a, e))
    return merged


def _call_sites(img):
    """(BLX address, return address) of the runner's timed call (time_d / time_f)."""
    sites = set()
    for name in ("time_d", "time_f"):
        canon = img.alias.get(name)
        f = img.functions.get(canon) if canon else None
        if f is None:
            continue
        code = [(a, m) for a, m, _ in f.insns if not m.startswith(".")]
        for i, (a, m) in enumerate(code):
            if me._strip_cond(me._base_mnemonic(m))[0] == "blx" and i + 1 < len(code):
                sites.add((a, code[i + 1][0]))
    return sites


class _Pricer:
    """Cycles of an executed instruction sequence, per the TRM table, with branch outcomes. Each
    address is decoded once: (size, branch taken cost or None, cost, cost after a single load/store,
    is a single load/store)."""

    def __init__(self, img):
        self.info = {}
        for f in img.functions.values():
            code = [(a, m, o) for a, m, o in f.insns if not m.startswith(".")]
            for i, (a, m, o) in enumerate(code):
                nxt = code[i + 1][0] if i + 1 < len(code) else a + 4
                self.info[a] = self._decode(m, o, nxt - a)

    @staticmethod
    def _decode(mnem, ops, size):
        base = me._strip_cond(me._base_mnemonic(mnem))[0]
        if base in _BRANCHES:
            taken = 1 + me.P_REFILL + (1 if base in ("tbb", "tbh") else 0)
            return (size, taken, 1, 1, False)
        c0, ls = me._insn_cycles(mnem, ops, False)
        c1, _ = me._insn_cycles(mnem, ops, True)
        if me._is_pop_pc(base, ops) or (base.startswith("ldr") and ops.replace(" ", "").startswith("pc,")):
            ls = False
        return (size, None, c0, c1, ls)

    def window(self, pcs):
        total, prev_ls, unknown = 0, False, 0
        info = self.info
        n = len(pcs)
        for i in range(n):
            pc = pcs[i]
            d = info.get(pc)
            if d is None:
                unknown += 1
                total += 1
                prev_ls = False
                continue
            size, taken_cost, c0, c1, ls = d
            if taken_cost is not None:
                total += taken_cost if (i + 1 == n or pcs[i + 1] != pc + size) else 1
                prev_ls = False
            else:
                total += c1 if prev_ls else c0
                prev_ls = ls
        return total, unknown


def trace_cycles(man, timeout=600, qemu="qemu-system-arm"):
    """Runs the QEMU image of a cross build (manifest man) traced; returns
    {(model, kernel, 'd'|'f'): [(cycles, instructions), ...] per input row}, or None when QEMU
    or the image is missing."""
    qemu = shutil.which(qemu)
    image = man["qemu_image"]
    if not qemu or not os.path.exists(image):
        return None
    img = me.Image(image, man["cross_prefix"])
    roots = []
    for m in man["models"]:
        for k in me.model_kernels(man, m):
            for s in ("d", "f"):
                fn = me.c_function(m, k, s)
                if fn in img.functions:
                    roots.append(fn)
    sites = _call_sites(img)
    if not sites:
        return None
    ranges = _ranges(img, roots)
    for blx, ret in sites:
        ranges.append((blx, ret + 2))
    dfilter = ",".join("0x%x+0x%x" % (a, e - a) for a, e in sorted(ranges))
    blx_at = {b for b, _ in sites}
    ret_at = {r for _, r in sites}
    pricer = _Pricer(img)

    tmp = tempfile.mkdtemp(prefix="mechgen_trace_")
    fifo = os.path.join(tmp, "exec.fifo")
    os.mkfifo(fifo)
    windows = []

    def reader():
        cur = None
        with open(fifo, errors="replace") as f:
            for line in f:
                # "Trace 0: 0x7f... [00800408/000008d4/00000110/ff000201] sym": the PC is the 2nd field
                j = line.find("[")
                if j < 0 or not line.startswith("Trace"):
                    continue
                try:
                    pc = int(line[j + 10:j + 18], 16)
                except ValueError:
                    m = _TRACE.match(line)
                    if not m:
                        continue
                    pc = int(m.group(1), 16)
                if cur is not None:
                    if pc in ret_at:
                        windows.append(cur)
                        cur = None
                        continue
                    cur.append(pc)
                elif pc in blx_at:
                    cur = [pc]

    t = threading.Thread(target=reader)
    t.start()
    cmd = [qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "null", "-singlestep",
           "-d", "exec,nochain", "-dfilter", dfilter, "-D", fifo,
           "-semihosting-config", "enable=on,target=native", "-kernel", image, "-append", "--timing-only"]
    try:
        p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=timeout)
    finally:
        # if QEMU never opened the log, unblock the reader
        if t.is_alive():
            try:
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
                os.close(fd)
            except OSError:
                pass
        t.join()
        shutil.rmtree(tmp, ignore_errors=True)
    labels = []
    for line in p.stdout.splitlines():
        f = line.split()
        if len(f) == 6 and f[0] == "T":
            labels.append(tuple(f[1:4]))
    if len(labels) != len(windows):
        raise RuntimeError("trace: %d timed calls in the trace but %d T lines in the output"
                           % (len(windows), len(labels)))
    out = defaultdict(list)
    for label, w in zip(labels, windows):
        if label[0] == "-":
            continue  # calibration calls
        cycles, _ = pricer.window(w)
        out[label].append((cycles, len(w)))
    return dict(out)
