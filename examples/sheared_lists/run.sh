#!/usr/bin/env bash
# The two neighbourhoods for a sheared box, side by side on the reference study's densest state point
# (N = 7200, 14.4:1:1 box, n sigma^3 = 0.9, alpha = 0.4, gamma_dot = 1): CellList (what `init` picks) and
# ShearedNeighbourList (lists whose spheres follow the streaming flow). The same steady state is continued
# with each; the viscosities agree within their errors, and the CPU time per collision is printed for both.
# Measured (doc/performance.md): about equal here, CellList clearly faster at n = 0.7, alpha = 0.7.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}"
collisions="${COLLISIONS:-1000000}"
mkdir -p "$out"
"$ricochet" init --cells 72,5,5 --density 0.9 --alpha 0.4 --shear-rate 1 --seed 7 -o "$out/start.xml.gz"
"$ricochet" run "$out/start.xml.gz" --collisions 1000000 -o "$out/steady.xml.gz" --quiet
"$ricochet" edit "$out/steady.xml.gz" -o "$out/steady_lists.xml.gz" --add-plugin ShearedNeighbourList
for case in steady steady_lists; do
  "$ricochet" run "$out/$case.xml.gz" --collisions "$collisions" -o "$out/$case.end.xml.gz" --summary "$out/$case.json" --quiet
done
python3 - "$out/steady.json" "$out/steady_lists.json" <<'PY'
import json, sys
for path, name in zip(sys.argv[1:], ("CellList", "ShearedNeighbourList")):
    d = json.load(open(path))
    print(f"{name:21s} eta (stress) {d['viscosity_stress']:.4f} +- {d['viscosity_stress_err']:.4f}   "
          f"{d['collisions_per_second'] / 1e6:.3f} M collisions/s (wall)   {d['events'] / d['collisions']:.3f} events/collision")
PY
