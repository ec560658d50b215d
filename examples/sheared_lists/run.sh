#!/usr/bin/env bash
# The neighbourhoods for a sheared box, side by side on the reference study's densest state point (N = 7200,
# 14.4:1:1 box, n sigma^3 = 0.9, alpha = 0.4, gamma_dot = 1): CellList with stencils (what `init` picks
# there: every cell keeps its candidates), plain CellList (candidates copied from 27 cells at every
# prediction), and ShearedNeighbourList (lists whose spheres follow the streaming flow). The same steady
# state is continued with each: the two CellList runs give the same trajectory to the last bit, so the same
# viscosity; the lists' agrees within its error. The rate of each is printed.
# Measured (doc/performance.md): stencils about 1.25x plain cells here, lists in between.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}"
collisions="${COLLISIONS:-1000000}"
mkdir -p "$out"
"$ricochet" init --cells 72,5,5 --density 0.9 --alpha 0.4 --shear-rate 1 --seed 7 -o "$out/start.xml.gz"
"$ricochet" run "$out/start.xml.gz" --collisions 1000000 -o "$out/steady.xml.gz" --quiet
# Each variant through the same edit, so that all three start from re-predicted events.
"$ricochet" edit "$out/steady.xml.gz" -o "$out/steady_stencils.xml.gz" --add-plugin CellList:stencils=true
"$ricochet" edit "$out/steady.xml.gz" -o "$out/steady_cells.xml.gz" --add-plugin CellList:stencils=false
"$ricochet" edit "$out/steady.xml.gz" -o "$out/steady_lists.xml.gz" --add-plugin ShearedNeighbourList
for case in steady_stencils steady_cells steady_lists; do
  "$ricochet" run "$out/$case.xml.gz" --collisions "$collisions" -o "$out/$case.end.xml.gz" --summary "$out/$case.json" --quiet
done
python3 - "$out" <<'PY'
import json, sys
for case, name in (("steady_stencils", "CellList, stencils"), ("steady_cells", "CellList"), ("steady_lists", "ShearedNeighbourList")):
    d = json.load(open(f"{sys.argv[1]}/{case}.json"))
    print(f"{name:21s} eta (stress) {d['viscosity_stress']:.4f} +- {d['viscosity_stress_err']:.4f}   "
          f"{d['collisions_per_second'] / 1e6:.3f} M collisions/s (wall)   {d['events'] / d['collisions']:.3f} events/collision")
PY
