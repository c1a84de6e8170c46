#!/usr/bin/env python3
"""The hostile-input corpus: every tests/models/hostile/*.yaml is run through
`mechgen generate FILE -o SCRATCH` under a timeout. A file whose first line is
`# expect: error LINE:COL TEXT` must exit 3 with a first stderr line that starts with
`FILE:LINE:COL: error:` and contains TEXT, and must leave no file behind; one with
`# expect: accepted` must exit 0, and the C++ it generates must compile with
-Wall -Wextra -Werror -fsyntax-only. No case may crash (a signal) or hang (the timeout).

usage: run.py MECHGEN SOURCE_DIR SCRATCH [CXX]
"""
import glob
import os
import re
import shutil
import subprocess
import sys

TIMEOUT = 30


def main():
    mechgen, source, scratch = sys.argv[1:4]
    cxx = sys.argv[4] if len(sys.argv) > 4 else "g++"
    files = sorted(glob.glob(os.path.join(source, "tests", "models", "hostile", "*.yaml")))
    if len(files) < 50:
        print("too few hostile files: %d" % len(files))
        return 1
    shutil.rmtree(scratch, ignore_errors=True)
    failures = []
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        with open(path, encoding="utf-8", errors="replace") as f:
            first = f.readline().rstrip("\n")
        out = os.path.join(scratch, name)
        problem = run_case(mechgen, source, path, first, out, cxx)
        print("%-45s %s" % (name, problem or "ok"))
        if problem:
            failures.append(name)
    print("%d files, %d failures%s" % (len(files), len(failures), (": " + " ".join(failures)) if failures else ""))
    return 1 if failures else 0


def run_case(mechgen, source, path, first, out, cxx):
    accepted = first == "# expect: accepted"
    m = re.match(r"# expect: error (\d+):(\d+) (.+)$", first)
    if not accepted and not m:
        return "no '# expect: error LINE:COL TEXT' or '# expect: accepted' first line"
    try:
        run = subprocess.run([mechgen, "generate", path, "-o", out], capture_output=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return "hangs (more than %d s)" % TIMEOUT
    if run.returncode < 0:
        return "crashes with signal %d" % -run.returncode
    stderr = run.stderr.decode("utf-8", "replace")
    line = stderr.split("\n", 1)[0]
    if accepted:
        if run.returncode != 0:
            return "exit %d, expected 0: %s" % (run.returncode, line)
        return compiles(out, source, cxx)
    if run.returncode != 3:
        return "exit %d, expected 3: %s" % (run.returncode, line)
    prefix = "%s:%s:%s: error:" % (path, m.group(1), m.group(2))
    if not line.startswith(prefix):
        return "first stderr line does not start with '%s': %s" % (prefix, line[:200])
    if m.group(3) not in line:
        return "message lacks '%s': %s" % (m.group(3), line[:200])
    left = [os.path.join(d, f) for d, _, fs in os.walk(out) for f in fs] if os.path.exists(out) else []
    if left:
        return "a failed run left files: %s" % left[:3]
    return None


def compiles(out, source, cxx):
    models = [d for d in os.listdir(out) if os.path.isdir(os.path.join(out, d))] if os.path.isdir(out) else []
    if len(models) != 1:
        return "generated %s, expected one model folder" % models
    model = models[0]
    folder = os.path.join(out, model)
    main = os.path.join(out, "include_umbrella.cpp")
    with open(main, "w") as f:
        f.write('#include "%s/%s.hpp"\n' % (model, model))
    flags = ["-std=c++17", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", "-I", out, "-I", folder,
             "-I", os.path.join(source, "runtime")]
    for unit in [main, os.path.join(folder, "mechgen_%s.cpp" % model)]:
        try:
            c = subprocess.run([cxx] + flags + [unit], capture_output=True, timeout=120)
        except subprocess.TimeoutExpired:
            return "compiling %s hangs" % unit
        if c.returncode != 0:
            return "does not compile: %s" % c.stderr.decode("utf-8", "replace")[:400]
    return None


if __name__ == "__main__":
    sys.exit(main())
