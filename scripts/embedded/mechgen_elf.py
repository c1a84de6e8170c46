"""Reading the cross-built images of the embedded test (python3 standard library only).

Wraps arm-none-eabi-readelf/-objdump/-size/-c++filt: the functions of an image with their
instructions, a call graph (direct calls, tail calls, and addresses taken through literal pools),
each function's stack frame, and a static Cortex-M4F cycle estimate. Used by check_symbols.py and
measure_kernels.py; nothing here names a model or a kernel.

Kernel names come from the model header's X-macro, expanded by the preprocessor (kernel_names()).
"""

import bisect
import json
import os
import re
import subprocess
from collections import Counter

# ---------------------------------------------------------------------------------------------
# Cortex-M4 (r0p1) timings used by the static estimate, from the ARM Cortex-M4 Technical
# Reference Manual: section 3.3.1 "Cortex-M4 instruction set summary" (Table 3-1) and, for the
# FPU, section 7.2.3 "FPU instruction set" (Table 7-1). P = pipeline refill after a taken branch,
# 1 to 3 cycles: taken as 2. N = number of registers transferred.
# ---------------------------------------------------------------------------------------------
P_REFILL = 2

TIMINGS_DOC = [
    ("ALU, MOV, shifts, bit-field, extend, CMP/TST, ADR, IT", "1"),
    ("MUL, SMULL/UMULL/SMLAL/UMLAL", "1"),
    ("MLA, MLS", "2"),
    ("SDIV, UDIV", "12 (worst case of 2-12)"),
    ("LDR/STR (byte, half, word)", "2; 1 when it directly follows another single load/store (pipelined)"),
    ("LDRD/STRD", "3"),
    ("LDM/STM, PUSH/POP", "1+N; POP with PC 1+N+P"),
    ("B, BL, BX, BLX (taken)", "1+P = 3"),
    ("conditional B, CBZ/CBNZ", "1+P/2 = 2 (taken half the time)"),
    ("VADD/VSUB/VMUL/VNMUL/VABS/VNEG/VCMP/VCVT .F32, VMOV, VMRS/VMSR", "1"),
    ("VMLA/VMLS/VNMLA/VNMLS, VFMA/VFMS/VFNMA/VFNMS .F32", "3"),
    ("VDIV.F32, VSQRT.F32", "14"),
    ("VLDR/VSTR .32", "2"),
    ("VLDR/VSTR .64, VMOV (two core registers <-> D/S pair)", "3 / 2"),
    ("VLDM/VSTM, VPUSH/VPOP", "1+N (N single-precision registers)"),
]

# Double arithmetic has no hardware on FPv4-SP: it goes through libgcc's soft-float routines
# (ieee754-df.S). The TRM gives no numbers for them; these are assumed costs for normal operands
# (the fast path, including call and return), used instead of summing the routines' code.
LIBCALL_CYCLES = {
    "__aeabi_dadd": 60, "__aeabi_dsub": 60, "__aeabi_drsub": 60,
    "__aeabi_dmul": 60, "__aeabi_ddiv": 250,
    "__aeabi_dcmpeq": 25, "__aeabi_dcmplt": 25, "__aeabi_dcmple": 25, "__aeabi_dcmpge": 25,
    "__aeabi_dcmpgt": 25, "__aeabi_dcmpun": 25,
    "__aeabi_cdcmpeq": 20, "__aeabi_cdcmple": 20, "__aeabi_cdrcmple": 20,
    "__aeabi_i2d": 25, "__aeabi_ui2d": 25, "__aeabi_l2d": 40, "__aeabi_ul2d": 40,
    "__aeabi_f2d": 20, "__aeabi_d2f": 25, "__aeabi_d2iz": 25, "__aeabi_d2uiz": 25,
    "__aeabi_d2lz": 40, "__aeabi_d2ulz": 40,
}

# Symbols no kernel may need (docs/architecture.md, kernel conventions: no heap, no exceptions, no RTTI, no I/O).
FORBIDDEN = [
    (re.compile(r"^(_?malloc|_?free|_?calloc|_?realloc|memalign|_malloc_r|_free_r|_calloc_r|"
                r"_realloc_r|_sbrk|_sbrk_r|posix_memalign|aligned_alloc)$"), "heap allocation"),
    (re.compile(r"^_Zn[wa]"), "operator new"),
    (re.compile(r"^_Zd[la]"), "operator delete"),
    (re.compile(r"^__cxa_"), "C++ exception/RTTI/guard runtime (__cxa_*)"),
    (re.compile(r"^__gxx_personality|^_Unwind_|^__aeabi_unwind_cpp_pr"), "exception unwinding"),
    (re.compile(r"^_ZTI|^_ZTS"), "RTTI type info"),
    (re.compile(r"printf|^_?puts$|^_?putchar$|^_?fwrite$|^_write(_r)?$"), "formatted / stdio output"),
]
# Double-precision work: the soft-float helpers (__aeabi_d*, conversions to/from double, double
# compares) and their GCC names.
DOUBLE_HELPER = re.compile(r"^__aeabi_(d|cd|[a-z0-9]*2d$)|^__(add|sub|mul|div|neg|extendsf|truncdf|"
                           r"fixdf|fixunsdf|floatsi|floatunsi|floatdi|floatundi|eq|ne|lt|le|gt|ge|"
                           r"unord)df[0-9]")
# Global mutable state a kernel may drag in through libm (errno and the reentrancy structure).
MUTABLE_STATE_HINT = re.compile(r"^(__errno|errno|_impure_ptr|_impure_data|impure_data|__fdlib_version)$")


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, **kw).stdout


def load_manifest(build_dir):
    path = os.path.join(build_dir, "embedded_manifest.json")
    with open(path) as f:
        man = json.load(f)
    for m in man["models"]:
        m.setdefault("c_prefix", "mechgen")
    return man


def c_function(m, kernel, scalar):
    """Name of a kernel's flat C ABI function: <prefix>_<model>_<kernel>_<f|d>."""
    return "%s_%s_%s_%s" % (m.get("c_prefix", "mechgen"), m["name"], kernel, scalar)


def model_kernels(man, m, cc=None):
    """The kernels of manifest model m, in X-macro order."""
    return kernel_names(m["header"], m["name"], man["include_dirs"], cc or man["cross_prefix"] + "gcc",
                        m.get("c_prefix", "mechgen"))


def kernel_names(header, model, include_dirs=(), cc="cc", c_prefix="mechgen"):
    """The kernels of a model, in X-macro order, by expanding <PREFIX>_<MODEL>_KERNELS(X) (the prefix
    is `mechgen generate --c-prefix`, "mechgen" by default)."""
    src = ('#include "%s"\n#define MECHGEN_KERNEL_NAME(k, K) @@KERNEL@@ k\n'
           "%s_%s_KERNELS(MECHGEN_KERNEL_NAME)\n" % (header, c_prefix.upper(), model.upper()))
    cmd = [cc, "-E", "-P", "-x", "c"] + ["-I" + d for d in include_dirs] + ["-"]
    out = subprocess.run(cmd, input=src, check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True).stdout
    return re.findall(r"@@KERNEL@@\s+([A-Za-z_][A-Za-z0-9_]*)", out)


class Function:
    def __init__(self, name, addr, size):
        self.name = name
        self.addr = addr
        self.size = size
        self.insns = []          # (addr, mnemonic, operands)
        self.calls = Counter()   # callee name -> number of call sites (BL/BLX/tail B)
        self.refs = set()        # symbols whose address the function loads (literal pool words)
        self.indirect = 0        # BLX/BX through a register other than LR
        self.back_targets = []   # targets of backward branches inside the function
        self.falls_into = None   # the next function, when this one's code runs on into it

    @property
    def backward_branches(self):
        """Backward branches that form loops: not those that jump back to a shared epilogue."""
        n = 0
        for t in self.back_targets:
            seq = [(m, o) for a, m, o in self.insns if a >= t][:4]
            epilogue = False
            for mnem, ops in seq:
                b = _strip_cond(_base_mnemonic(mnem))[0]
                if _is_pop_pc(b, ops) or (b == "bx" and ops.strip() == "lr"):
                    epilogue = True
                    break
                if b not in ("pop", "vpop", "add", "mov", "movs", "ldr", "ldmia", "ldm"):
                    break
            n += 0 if epilogue else 1
        return n


class Image:
    """One linked ELF image: symbols, functions with their disassembly, sections."""

    def __init__(self, path, prefix="arm-none-eabi-"):
        self.path = path
        self.prefix = prefix
        self.symbols = {}    # name -> (addr, size, type) ; type FUNC/OBJECT/NOTYPE
        self.functions = {}  # name -> Function
        self._by_addr = {}
        self._read_symbols()
        self._read_disassembly()
        self._frames = {}

    # -- symbols and sections -----------------------------------------------------------------
    def _read_symbols(self):
        out = run([self.prefix + "readelf", "-sW", self.path])
        for line in out.splitlines():
            f = line.split()
            if len(f) < 8 or not f[0].rstrip(":").isdigit():
                continue
            value, size, typ, ndx, name = int(f[1], 16), int(f[2]), f[3], f[6], f[7]
            if ndx in ("UND", "ABS") or typ in ("SECTION", "FILE") or name.startswith("$"):
                continue
            if typ == "FUNC":
                value &= ~1
            if name not in self.symbols or size > self.symbols[name][1]:
                self.symbols[name] = (value, size, typ)
        # Aliases (libgcc's __adddf3 = __aeabi_dadd, ...) share one Function under one canonical
        # name: the soft-float ABI name if there is one, else the shortest global name.
        by_addr = {}
        for name, (addr, size, typ) in self.symbols.items():
            if typ == "FUNC":
                by_addr.setdefault(addr, []).append(name)
        self.alias = {}
        for addr, names in by_addr.items():
            canon = sorted(names, key=lambda n: (n not in LIBCALL_CYCLES, not n.startswith("__aeabi_"),
                                                 n.startswith("_"), len(n), n))[0]
            size = max(self.symbols[n][1] for n in names)
            self.functions[canon] = Function(canon, addr, size)
            self._by_addr[addr] = canon
            for n in names:
                self.alias[n] = canon
        self._ranges = sorted((a, a + s, n) for n, (a, s, t) in self.symbols.items() if s > 0)
        self._starts = [r[0] for r in self._ranges]

    def symbol_at(self, addr):
        """Name of the symbol whose [addr, addr+size) holds addr (functions first), or None."""
        addr_f = addr & ~1
        if addr_f in self._by_addr:
            return self._by_addr[addr_f]
        i = bisect.bisect_right(self._starts, addr)
        while i > 0:
            i -= 1
            a, e, n = self._ranges[i]
            if a <= addr < e:
                return n
            if addr - a > 1 << 20:
                break
        return None

    def section_sizes(self):
        out = run([self.prefix + "size", "-A", "-d", self.path])
        sizes = {}
        for line in out.splitlines():
            f = line.split()
            if len(f) >= 3 and f[0].startswith(".") and f[1].isdigit():
                sizes[f[0]] = int(f[1])
        return sizes

    def flash_bytes(self):
        s = self.section_sizes()
        return sum(v for k, v in s.items() if k in (".text", ".mechgen_keep", ".rodata", ".ARM.extab",
                                                     ".ARM.exidx", ".init_array", ".data"))

    def words(self, symbol):
        """The 32-bit little-endian words of a data object (e.g. a table of function addresses)."""
        addr, size, _ = self.symbols[symbol]
        out = run([self.prefix + "objdump", "-s", "--start-address=0x%x" % addr,
                   "--stop-address=0x%x" % (addr + size), self.path])
        data = b""
        for line in out.splitlines():
            f = line.split()
            if len(f) >= 2 and re.match(r"^[0-9a-f]{4,}$", f[0]) and int(f[0], 16) >= addr:
                for chunk in f[1:5]:
                    if re.match(r"^[0-9a-f]{2,8}$", chunk):
                        data += bytes.fromhex(chunk)
        data = data[:size]
        return [int.from_bytes(data[i:i + 4], "little") for i in range(0, len(data) - 3, 4)]

    def ram_bytes(self):
        s = self.section_sizes()
        return s.get(".data", 0) + s.get(".bss", 0)

    # -- disassembly --------------------------------------------------------------------------
    def _read_disassembly(self):
        out = run([self.prefix + "objdump", "-d", "--no-show-raw-insn", self.path])
        head = re.compile(r"^([0-9a-f]+) <(.+)>:$")
        ins = re.compile(r"^\s+([0-9a-f]+):\t(\S+)(?:\t(.*))?$")
        target = re.compile(r"^([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>")
        cur = None
        for line in out.splitlines():
            m = head.match(line)
            if m:
                cur = self.functions.get(self.alias.get(m.group(2), ""))
                if cur is not None and cur.insns:
                    cur = None  # second alias label of a function already read
                continue
            m = ins.match(line)
            if not m or cur is None:
                continue
            addr, mnem, ops = int(m.group(1), 16), m.group(2), (m.group(3) or "")
            ops = ops.split("\t@")[0].split(" @ ")[0].strip()
            if cur.size > 0 and addr >= cur.addr + cur.size:
                continue
            cur.insns.append((addr, mnem, ops))
            base, _ = _strip_cond(_base_mnemonic(mnem))
            if mnem == ".word":
                try:
                    v = int(ops.split()[0], 16)
                except (ValueError, IndexError):
                    continue
                s = self.symbol_at(v)
                s = self.alias.get(s, s)
                if s is not None and s != cur.name and v != 0:
                    cur.refs.add(s)
                continue
            if base in ("bl", "blx", "b", "cbz", "cbnz"):
                t = target.match(ops.split(",")[-1].strip())
                if t:
                    taddr = int(t.group(1), 16)
                    tname = self._by_addr.get(taddr)
                    if tname is not None and tname != cur.name:
                        cur.calls[tname] += 1
                    elif cur.addr <= taddr < addr:
                        cur.back_targets.append(taddr)
                elif base in ("blx",):
                    cur.indirect += 1
            elif base == "bx" and ops.strip() != "lr":
                cur.indirect += 1

        # A function whose code runs on into the next symbol (libgcc's __aeabi_dsub flips a sign
        # and falls into __aeabi_dadd) calls it, as far as stack and reach are concerned.
        starts = sorted((f.addr, f.name) for f in self.functions.values())
        for i, (addr, name) in enumerate(starts):
            f = self.functions[name]
            code = [(a, m, o) for a, m, o in f.insns if not m.startswith(".") and m != "nop"]
            if not code or i + 1 >= len(starts):
                continue
            _, mnem, ops = code[-1]
            b, cond = _strip_cond(_base_mnemonic(mnem))
            ends = (b in ("b", "bx") and not cond) or _is_pop_pc(b, ops) or \
                (b.startswith("ldr") and ops.replace(" ", "").startswith("pc,"))
            nxt_addr, nxt = starts[i + 1]
            if not ends and code[-1][0] < nxt_addr and nxt_addr - code[-1][0] <= 4:
                f.calls[nxt] += 0  # an edge without a call site
                f.falls_into = nxt

    # -- call graph ---------------------------------------------------------------------------
    def reachable(self, root, include_refs=True):
        """All functions/objects reachable from root: {name: parent} (a spanning tree)."""
        parent = {root: None}
        todo = [root]
        while todo:
            n = todo.pop()
            f = self.functions.get(n)
            if f is None:
                continue
            succ = list(f.calls) + (sorted(f.refs) if include_refs else [])
            for s in succ:
                if s not in parent:
                    parent[s] = n
                    todo.append(s)
        return parent

    @staticmethod
    def chain(parent, name):
        path = []
        while name is not None:
            path.append(name)
            name = parent[name]
        return list(reversed(path))

    # -- stack --------------------------------------------------------------------------------
    def frame(self, name, su_frames=None):
        """Own stack frame of a function in bytes: the compiler's (-fstack-usage, via su_frames)
        when known, else from its prologue (PUSH/STMDB/VPUSH/SUB SP)."""
        if su_frames and name in su_frames:
            return su_frames[name]
        f = self.functions.get(name)
        if f is None:
            return 0
        depth = best = 0
        epi_start = None
        for _, mnem, ops in f.insns:
            b = _base_mnemonic(mnem)
            n = _sp_delta(b, ops)
            if n is None:
                if epi_start is not None and not _is_return(b, ops, f, self):
                    epi_start = None
                elif epi_start is not None:
                    depth = epi_start     # code after a return is still inside the frame
                    epi_start = None
                continue
            if n > 0:
                depth += n
                best = max(best, depth)
                epi_start = None
            else:
                if epi_start is None:
                    epi_start = depth
                depth += n
                if _is_pop_pc(b, ops):
                    depth = epi_start
                    epi_start = None
        return best

    def max_stack(self, root, su_frames=None):
        """Worst-case stack of root's call tree: (bytes, chain, notes)."""
        memo = {}
        notes = set()

        def visit(n, onpath):
            if n in memo:
                return memo[n]
            if n in onpath:
                notes.add("recursion")
                return (0, [])
            f = self.functions.get(n)
            own = self.frame(n, su_frames)
            best = (0, [])
            if f is not None:
                if f.indirect:
                    notes.add("indirect call")
                for c in f.calls:
                    r = visit(c, onpath | {n})
                    if r[0] > best[0]:
                        best = r
            res = (own + best[0], [n] + best[1])
            memo[n] = res
            return res

        total, path = visit(root, frozenset())
        return total, path, sorted(notes)

    # -- cycles -------------------------------------------------------------------------------
    def static_cycles(self, name):
        """Cycles of one pass over the function's own instructions (each counted once)."""
        f = self.functions.get(name)
        if f is None:
            return 0
        total = 0
        prev_single_ls = False
        for _, mnem, ops in f.insns:
            if mnem.startswith("."):
                continue
            c, single_ls = _insn_cycles(mnem, ops, prev_single_ls)
            total += c
            prev_single_ls = single_ls
        return total

    def estimate_cycles(self, root, own_code=()):
        """Static cost of one call of root. Its "own code" is root plus the functions of own_code
        (the model's translation unit, e.g. templates the compiler did not inline) it calls,
        transitively. Returns a dict:
          own_cycles   static cycles of the own code, each function once per call site
          cycles       own_cycles + soft-float helpers at LIBCALL_CYCLES
          insns        instructions of the own code, each function once
          libcalls     Counter of library calls made by the own code (per call, with multiplicity)
          uncounted    the part of libcalls with no assumed cost (libm, libc)
          loops        number of own-code functions with a loop (each loop counted once)
        """
        libcalls = Counter()
        seen = set()
        loops = [0]
        notes = set()

        def visit(n, onpath, mult):
            if n in onpath:
                notes.add("recursion")
                return 0
            f = self.functions.get(n)
            if f is None:
                return 0
            if n not in seen:
                seen.add(n)
                loops[0] += 1 if f.backward_branches else 0
            c = self.static_cycles(n)
            for callee, k in f.calls.items():
                if k == 0:
                    continue
                if callee in own_code and callee not in LIBCALL_CYCLES:
                    c += k * visit(callee, onpath | {n}, mult * k)
                else:
                    libcalls[callee] += k * mult
            return c

        own = visit(root, frozenset(), 1)
        soft = sum(LIBCALL_CYCLES[n] * k for n, k in libcalls.items() if n in LIBCALL_CYCLES)
        return {"own_cycles": own, "cycles": own + soft,
                "insns": sum(self.instruction_count(n) for n in seen), "libcalls": libcalls,
                "uncounted": Counter({n: k for n, k in libcalls.items() if n not in LIBCALL_CYCLES}),
                "loops": loops[0], "notes": sorted(notes)}

    def instruction_count(self, name):
        f = self.functions.get(name)
        return 0 if f is None else sum(1 for _, m, _ in f.insns if not m.startswith("."))

    _demangled = {}

    def demangle(self, name):
        if not name.startswith("_Z"):
            return name
        if name not in Image._demangled:
            try:
                Image._demangled[name] = run([self.prefix + "c++filt", name]).strip()
            except (OSError, subprocess.CalledProcessError):
                Image._demangled[name] = name
        return Image._demangled[name]


def read_su_frames(object_dir):
    """Own frames from -fcallgraph-info=su (.ci files: mangled name -> bytes) under object_dir."""
    frames = {}
    node = re.compile(r'node: \{ title: "([^"]+)" label: "[^"]*\\n(\d+) bytes \((static|dynamic|bounded)')
    for root, _, files in os.walk(object_dir):
        for fn in files:
            if fn.endswith(".ci"):
                with open(os.path.join(root, fn)) as f:
                    for m in node.finditer(f.read()):
                        # local functions are titled "<file>:<mangled name>"
                        frames[m.group(1).rsplit(":", 1)[-1]] = int(m.group(2))
    return frames


# ---------------------------------------------------------------------------------------------
_COND = ("eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le", "al")


def _base_mnemonic(mnem):
    m = mnem.lower().split(".")[0]
    return m


def _strip_cond(m):
    """('b', True) for 'bne'; handles the S suffix loosely (adds -> add)."""
    for c in _COND:
        if m.endswith(c) and len(m) > len(c) and m[:-len(c)] in (
                "b", "bx", "bl", "blx", "mov", "add", "sub", "ldr", "str", "pop", "push", "vmov", "it",
                "movs", "adds", "subs", "cmp", "orr", "and", "eor", "vmrs", "vldr", "vstr", "mvn", "rsb",
                "ldrb", "strb", "ldrh", "strh", "bic", "lsl", "lsr", "asr", "neg", "tst", "cmn"):
            return m[:-len(c)], True
    return m, False


def _reglist_count(ops):
    m = re.search(r"\{([^}]*)\}", ops)
    if not m:
        return 0
    n = 0
    for part in m.group(1).split(","):
        part = part.strip()
        r = re.match(r"([rsd])(\d+)-[rsd](\d+)$", part)
        if r:
            n += int(r.group(3)) - int(r.group(2)) + 1
        elif part:
            n += 1
    return n


def _reglist_bytes(ops):
    m = re.search(r"\{([^}]*)\}", ops)
    if not m:
        return 0
    size = 8 if re.search(r"\bd\d+", m.group(1)) else 4
    return _reglist_count(ops) * size


def _sp_delta(b, ops):
    """Bytes the instruction pushes onto the stack (> 0) or pops (< 0); None if SP is untouched."""
    o = ops.replace(" ", "")
    if b in ("push", "vpush"):
        return _reglist_bytes(ops)
    if b in ("pop", "vpop"):
        return -_reglist_bytes(ops)
    if b in ("stmdb", "stmfd") and o.startswith("sp!"):
        return _reglist_bytes(ops)
    if b in ("ldmia", "ldm", "ldmfd") and o.startswith("sp!"):
        return -_reglist_bytes(ops)
    m = re.search(r"\[sp,#-(\d+)\]!$", o)
    if m and (b.startswith("str") or b in ("vstr", "vstmdb")):
        return int(m.group(1))                     # str lr, [sp, #-8]!
    m = re.search(r"\[sp\],#(\d+)$", o)
    if m and (b.startswith("ldr") or b == "vldr"):
        return -int(m.group(1))                    # ldr pc, [sp], #8
    if b in ("sub", "subw") and (o.startswith("sp,#") or o.startswith("sp,sp,#")):
        return int(o.split("#")[1], 0)
    if b in ("add", "addw") and (o.startswith("sp,#") or o.startswith("sp,sp,#")):
        return -int(o.split("#")[1], 0)
    return None


def _is_pop_pc(b, ops):
    """POP {..., pc} or LDMIA sp!, {..., pc}: a return."""
    o = ops.replace(" ", "")
    return "pc" in o and (b == "pop" or (b in ("ldm", "ldmia", "ldmfd") and o.startswith("sp!")))


def _is_return(b, ops, f, image):
    if b == "bx" and ops.strip() == "lr":
        return True
    if _is_pop_pc(b, ops):
        return True
    if b == "b":
        t = re.match(r"^([0-9a-f]+) <([^>+]+)>", ops.strip())
        return bool(t) and t.group(2) != f.name
    return False


def _insn_cycles(mnem, ops, prev_single_ls):
    """(cycles, is_single_load_store) of one instruction, per TIMINGS_DOC."""
    m = mnem.lower()
    parts = m.split(".")
    base = parts[0]
    suffix = parts[1:]
    if base.startswith("v"):
        return _fpu_cycles(base, suffix, ops), base in ("vldr", "vstr")
    b, cond = _strip_cond(base)
    if b in ("b",):
        return (1 + P_REFILL // 2 if cond else 1 + P_REFILL), False
    if b in ("cbz", "cbnz"):
        return 1 + P_REFILL // 2, False
    if b in ("bl", "blx", "bx"):
        return 1 + P_REFILL, False
    if b in ("pop", "ldm", "ldmia", "ldmfd", "ldmdb"):
        return 1 + _reglist_count(ops) + (P_REFILL if "pc" in ops else 0), False
    if b in ("push", "stmdb", "stm", "stmia"):
        return 1 + _reglist_count(ops), False
    if b in ("ldrd", "strd"):
        return 3, False
    if b.startswith("ldr") or b.startswith("str"):
        if "pc" in ops.split(",")[0]:
            return 2 + P_REFILL, False
        return (1 if prev_single_ls else 2), True
    if b in ("mla", "mls"):
        return 2, False
    if b in ("sdiv", "udiv"):
        return 12, False
    if b in ("tbb", "tbh"):
        return 2 + P_REFILL, False
    return 1, False


def _fpu_cycles(base, suffix, ops):
    b, _ = _strip_cond(base)
    if b in ("vdiv", "vsqrt"):
        return 14
    if b in ("vmla", "vmls", "vnmla", "vnmls", "vfma", "vfms", "vfnma", "vfnms"):
        return 3
    if b in ("vldr", "vstr"):
        return 3 if ("64" in suffix or re.match(r"\s*d\d", ops)) else 2
    if b in ("vldm", "vldmia", "vldmdb", "vstm", "vstmia", "vstmdb", "vpush", "vpop"):
        return 1 + _reglist_count(ops) * (2 if re.search(r"\bd\d+", ops) else 1)
    if b == "vmov":
        regs = [r.strip() for r in ops.split(",")]
        if len(regs) >= 3:  # two core registers <-> D or S pair
            return 2
        return 1
    return 1
