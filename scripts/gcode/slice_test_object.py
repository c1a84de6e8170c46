#!/usr/bin/env python3
"""Slices a test object into G-code as a slicer would, for `mechgen gcode`.

The object: a cylinder of 30 mm diameter and 4.5 mm height, centred on the bed's origin, in
layers of 0.3 mm. Each layer: two perimeters (72-sided polygons, outer first), then rectilinear
infill at 1.2 mm spacing whose direction alternates between +45 and -45 degrees, connected
in a zig-zag. Between the parts: a retraction, a travel move (G0) and an unretraction.
Acceleration and speed change per feature (M204 P/T, F), as slicers write them.

Usage: scripts/gcode/slice_test_object.py [OUT]   (default examples/gcode/test_cylinder.gcode)
       scripts/gcode/slice_test_object.py --check [FILE]   exit 1 unless FILE is what it writes
The output is deterministic (no time stamps): re-running it reproduces the committed file.
"""
import math
import sys

DIAMETER = 30.0        # mm
LAYER = 0.3            # mm
LAYERS = 15
LINE_WIDTH = 0.45      # mm
FILAMENT = 1.75        # mm
SIDES = 72
INFILL_SPACING = 1.2   # mm
PERIMETERS = 2

FIRST_LAYER_FEED = 1200   # mm/min
PERIMETER_FEED = 2400
INFILL_FEED = 4800
TRAVEL_FEED = 9000
RETRACT = 0.8             # mm of filament
RETRACT_FEED = 2100


class Writer:
    def __init__(self):
        self.lines = []
        self.e = 0.0
        self.at = (0.0, 0.0)

    def emit(self, text):
        self.lines.append(text)

    def extrude_to(self, x, y, feed=None):
        dx, dy = x - self.at[0], y - self.at[1]
        length = math.hypot(dx, dy)
        # filament length for a track of LINE_WIDTH x LAYER over `length`
        self.e += length * LINE_WIDTH * LAYER / (math.pi * (FILAMENT / 2) ** 2)
        f = f" F{feed}" if feed else ""
        self.emit(f"G1 X{x:.3f} Y{y:.3f} E{self.e:.5f}{f}")
        self.at = (x, y)

    def travel_to(self, x, y):
        self.e -= RETRACT
        self.emit(f"G1 E{self.e:.5f} F{RETRACT_FEED} ; retract")
        self.emit(f"G0 X{x:.3f} Y{y:.3f} F{TRAVEL_FEED}")
        self.e += RETRACT
        self.emit(f"G1 E{self.e:.5f} F{RETRACT_FEED} ; unretract")
        self.at = (x, y)


def perimeter(w, radius, feed):
    points = [(radius * math.cos(2 * math.pi * k / SIDES), radius * math.sin(2 * math.pi * k / SIDES))
              for k in range(SIDES + 1)]
    w.travel_to(*points[0])
    w.emit(f"G1 F{feed}")
    for x, y in points[1:]:
        w.extrude_to(x, y)


def infill_lines(radius, angle):
    """Chords of the circle of `radius` perpendicular to the direction `angle` (rad), zig-zag."""
    c, s = math.cos(angle), math.sin(angle)
    lines = []
    n = int(radius // INFILL_SPACING)
    for k in range(-n, n + 1):
        offset = k * INFILL_SPACING
        half = math.sqrt(max(radius * radius - offset * offset, 0.0))
        if half < 0.5:
            continue
        # along (c, s), offset along (-s, c)
        a = (offset * -s - half * c, offset * c - half * s)
        b = (offset * -s + half * c, offset * c + half * s)
        lines.append((a, b) if len(lines) % 2 == 0 else (b, a))
    return lines


def layer(w, index):
    z = LAYER * (index + 1)
    first = index == 0
    w.emit(f";LAYER:{index}")
    w.emit("G92 E0")
    w.e = 0.0
    w.emit(f"G0 Z{z:.3f} F{TRAVEL_FEED}")
    w.emit("M204 P1500 T5000 ; perimeters")
    outer = DIAMETER / 2 - LINE_WIDTH / 2
    for p in range(PERIMETERS):
        perimeter(w, outer - p * LINE_WIDTH, FIRST_LAYER_FEED if first else PERIMETER_FEED)
    w.emit("M204 P3000 ; infill")
    inner = outer - PERIMETERS * LINE_WIDTH + LINE_WIDTH * 0.3  # a little overlap with the perimeter
    chords = infill_lines(inner, math.radians(45 if index % 2 == 0 else -45))
    w.travel_to(*chords[0][0])
    w.emit(f"G1 F{FIRST_LAYER_FEED if first else INFILL_FEED}")
    for a, b in chords:
        if (a[0], a[1]) != w.at:
            w.extrude_to(*a)  # the zig-zag's connection along the perimeter
        w.extrude_to(*b)


def main():
    args = sys.argv[1:]
    check = bool(args) and args[0] == "--check"
    if check:
        args = args[1:]
    out = args[0] if args else "examples/gcode/test_cylinder.gcode"
    w = Writer()
    w.emit("; test object for mechgen gcode: written by scripts/gcode/slice_test_object.py")
    w.emit(f"; cylinder {DIAMETER} mm x {LAYER * LAYERS:.1f} mm, {LAYERS} layers of {LAYER} mm, "
           f"{PERIMETERS} perimeters, rectilinear infill at {INFILL_SPACING} mm, +-45 degrees")
    w.emit("G21 ; millimetres")
    w.emit("G90 ; absolute coordinates")
    w.emit("M82 ; absolute extrusion")
    w.emit("M201 X9000 Y9000 Z9000 ; axis acceleration caps")
    w.emit("M204 S3000")
    w.emit("G92 E0")
    w.emit(f"G0 X0 Y0 Z5 F{TRAVEL_FEED}")
    for i in range(LAYERS):
        layer(w, i)
    w.emit("G1 E-2 F2100 ; final retraction")
    w.emit(f"G0 Z20 F{TRAVEL_FEED}")
    w.emit("G0 X0 Y0")
    w.emit("G4 P500 ; rest")
    text = "\n".join(w.lines) + "\n"
    if check:
        with open(out) as f:
            if f.read() != text:
                sys.exit(f"{out} is not what scripts/gcode/slice_test_object.py writes: run it again")
        print(f"{out}: current ({len(w.lines)} lines)")
        return
    with open(out, "w") as f:
        f.write(text)
    print(f"{out}: {len(w.lines)} lines")


if __name__ == "__main__":
    main()
