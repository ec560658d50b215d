#!/usr/bin/env bash
# Sheared inelastic hard spheres at a state point of the reference study: N = 7200 in a 14.4:1:1 box
# (FCC 72x5x5), n sigma^3 = 0.7, alpha = 0.7, Lees-Edwards + SLLOD with gamma_dot = 1. Equilibrates, runs a
# production stretch, and prints both viscosity estimates against the reference value (eta* = 0.4801 +- 0.0008).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}"
equilibrate="${EQUILIBRATE:-1000000}"
production="${PRODUCTION:-2000000}"
mkdir -p "$out"
"$ricochet" init --cells 72,5,5 --density 0.7 --alpha 0.7 --shear-rate 1 --seed 7 -o "$out/start.xml.gz"
"$ricochet" run "$out/start.xml.gz" --collisions "$equilibrate" -o "$out/steady.xml.gz" --quiet
"$ricochet" run "$out/steady.xml.gz" --collisions "$production" -o "$out/end.xml.gz" --summary "$out/summary.json"
python3 - "$out/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
ref = 0.4801  # reference study, N = 7200, 14.4:1:1 (tests/data/paper_viscosity_subset.csv)
for key in ("viscosity_stress", "viscosity_dissipation"):
    v, e = d[key], d[key + "_err"]
    print(f"{key:22s} {v:.4f} +- {e:.4f}   reference {ref}   ({100 * (v / ref - 1):+.1f} %)")
PY
