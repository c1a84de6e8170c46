#!/bin/sh
# mechgen calibrate against RepRapFirmware's 6- and 7-factor method on the same synthetic probes
# (docs/calibration.md): probes from the independent reference for a perturbed geometry, with
# and without 10 µm of trigger noise; prints each method's final residual and iterations.
# Usage: scripts/calibration_report.sh [BUILD_DIR]   (default: build; needs the test targets)
set -eu
build=${1:-build}
mechgen=$build/generator/mechgen
tool=$build/tests/delta_probe_tool
model=models/prismatic_delta_calibrated.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# the true geometry: endstops, delta radius (s_B), two tower angles and, for 7 factors, the rod
six="e1=0.0014 e2=-0.0017 e3=0.0020 s_B=0.2196 da1=0.012217304763960306 da2=-0.015707963267948967"
for factors in 6 7; do
  truth=$six
  fit=e1,e2,e3,s_B,da1,da2
  if [ $factors = 7 ]; then truth="$six l=0.2161"; fit=$fit,l; fi
  for noise in 0 1e-5; do
    # shellcheck disable=SC2086  # the trims are separate words
    "$tool" probes --count 16 --radius 0.07 --noise $noise --seed 3 $truth > "$work/probes.csv"
    echo "== $factors factors, trigger noise $noise m, 16 probes"
    "$mechgen" calibrate $model --probes "$work/probes.csv" --fit $fit > "$work/report.txt" || true
    sed -n '2,4p' "$work/report.txt" | sed 's/^/mechgen: /'
    "$tool" rrf "$work/probes.csv" --factors $factors --iterations 100 | sed -n '1,2p'
    "$tool" rrf "$work/probes.csv" --factors $factors --iterations 2 | sed -n '2p' | sed 's/^ */  RRF default (2 iterations): /'
  done
done
