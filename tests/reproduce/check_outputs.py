#!/usr/bin/python3
"""Runs a reproduction program and checks what it wrote into its output folder (docs/reproduce.md):

- summary.txt exists and is what the program printed;
- every CSV file has a header whose every column is "name [unit]";
- every row has as many cells as the header, none empty, each a number written with 17
  significant digits ('%.17g': the text is exactly what '%.17g' makes of its value, so every
  double round-trips);
- a CSV above 10 000 rows has a decimated NAME_plot.csv beside it, of at most 5 001 rows.

  check_outputs.py OUTPUT_DIR PROGRAM [ARGUMENT...]   (the program's arguments, OUTPUT_DIR among them)
"""
import pathlib
import re
import subprocess
import sys

COLUMN = re.compile(r"^[A-Za-z][A-Za-z0-9_]* \[[^\[\]]+\]$")


def check_csv(path):
    problems = []
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
        for column in header:
            if not COLUMN.match(column):
                problems.append(f"{path.name}: header column {column!r} is not 'name [unit]'")
        rows = 0
        for number, line in enumerate(f, start=2):
            rows += 1
            cells = line.rstrip("\n").split(",")
            if len(cells) != len(header):
                problems.append(f"{path.name}:{number}: {len(cells)} cells, the header has {len(header)}")
            for k, cell in enumerate(cells):
                if cell == "":
                    problems.append(f"{path.name}:{number}: column {k + 1} is empty")
                    continue
                try:
                    value = float(cell)
                except ValueError:
                    problems.append(f"{path.name}:{number}: {cell!r} is not a number")
                    continue
                if "%.17g" % value != cell:
                    problems.append(f"{path.name}:{number}: {cell!r} is not written with 17 significant digits")
            if len(problems) > 20:
                break
    return rows, problems


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    run = subprocess.run(sys.argv[2:], stdout=subprocess.PIPE, text=True)
    sys.stdout.write(run.stdout)
    if run.returncode != 0:
        print(f"check_outputs: {sys.argv[2]} exited with {run.returncode}", file=sys.stderr)
        return 1
    problems = []
    summary = out / "summary.txt"
    if not summary.is_file():
        problems.append("no summary.txt")
    elif summary.read_text() != run.stdout:
        problems.append("summary.txt is not what the program printed")
    rows = {}
    for path in sorted(out.glob("*.csv")):
        rows[path.name], found = check_csv(path)
        problems += found
    if not rows:
        problems.append("no CSV file")
    for name, count in rows.items():
        if count > 10000 and not name.endswith("_plot.csv"):
            plot = name[:-4] + "_plot.csv"
            if plot not in rows:
                problems.append(f"{name} has {count} rows and no decimated {plot}")
            elif rows[plot] > 5001:
                problems.append(f"{plot} has {rows[plot]} rows, more than 5001")
    for problem in problems[:20]:
        print("check_outputs: " + problem, file=sys.stderr)
    print(f"check_outputs: {len(rows)} CSV files, {sum(rows.values())} rows checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
