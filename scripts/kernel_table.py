#!/usr/bin/env python3
"""Writes docs/kernels.md: every generated kernel with its inputs, outputs and operation counts,
read from the headers in generated/ (which mechgen writes). With --check, compares instead of
writing and exits 1 when docs/kernels.md is stale (a test runs that)."""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
lines = [
    "# Generated kernels",
    "",
    "Every kernel in `generated/`, as its header states it (regenerate this page with",
    "`python3 scripts/kernel_table.py`; a test fails when it is stale). Operation counts are of the",
    "optimised straight-line code with the parameters at run time (`Params<T>`); status checks are",
    "not counted. For Newton kernels the first count is per iteration, the second what the step",
    "needs from the inputs alone (computed once, before the iterations), the third the work once",
    "converged; a kernel with the model's closed form for the direct kinematics never iterates.",
    "The work on parameters only is what `--bake` folds into constants (and what a hand-written",
    "kernel precomputes once). `mechgen check models/*.yaml` prints the counts before and after",
    "optimisation.",
    "",
]
for folder in sorted(p for p in (root / "generated").iterdir() if p.is_dir()):
    lines += [f"## {folder.name}", "", "| kernel | inputs | outputs | operations | of which on parameters only | implements |",
              "|---|---|---|---|---|---|"]
    header = (folder / f"mechgen_{folder.name}.h").read_text()
    kernels = re.findall(r"^\s*X\((\w+), \w+\)", header, re.M)
    for kernel in kernels:
        text = (folder / f"{kernel}.hpp").read_text()
        inputs = re.search(rf"{kernel}_input_names\[\] = \{{(.*?)\}};", text).group(1).replace('"', "")
        outputs = re.search(rf"{kernel}_output_names\[\] = \{{(.*?)\}};", text).group(1).replace('"', "")
        ops = re.findall(r"^// (?:Operations[^:]*|Before the iterations, once|Then, once): (.*?)(?: \(status checks not counted\))?\.$", text, re.M)
        implements = re.search(r"^// Implements: (.*)\.$", text, re.M).group(1)
        invariant = re.search(r"^// Of these, (.*) on parameters only", text, re.M)
        invariant = invariant.group(1) if invariant else "none"
        lines.append(f"| `{kernel}` | {inputs} | {outputs} | {'; '.join(ops)} | {invariant} | {implements} |")
    lines.append("")
text = "\n".join(lines)
target = root / "docs" / "kernels.md"
if "--check" in sys.argv:
    if not target.exists() or target.read_text() != text:
        print("docs/kernels.md is stale: run python3 scripts/kernel_table.py", file=sys.stderr)
        sys.exit(1)
    print("docs/kernels.md matches generated/")
else:
    target.write_text(text)
