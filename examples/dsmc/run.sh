#!/usr/bin/env bash
# DSMC of the Enskog equation in uniform shear flow at n sigma^3 = 0.5, alpha = 0.9 (N = 1372 velocity
# samples): build the state, relax to the steady state, then a production run with a JSON summary.
# Expected (reduced units m = sigma = gamma_dot = 1; an independent Enskog DSMC, see doc/dsmc.md):
#   temperature 1.301, viscosity_stress = viscosity_dissipation = 0.585, pressure 2.109, mean_free_time 0.1133.
# About 10-20 s on one core. Set RICOCHET to the binary, OUT to the output directory.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}"
mkdir -p "$out"
"$ricochet" init --dsmc --samples 1372 --density 0.5 --alpha 0.9 --shear-rate 1 --seed 3 -o "$out/dsmc.xml.gz"
"$ricochet" run "$out/dsmc.xml.gz" --collisions 500000 -o "$out/dsmc.steady.xml.gz" --quiet
"$ricochet" run "$out/dsmc.steady.xml.gz" --collisions 3000000 -o "$out/dsmc.end.xml.gz" --summary "$out/dsmc.json"
python3 - "$out/dsmc.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
reference = {"temperature": 1.301, "viscosity_stress": 0.585, "viscosity_dissipation": 0.585, "pressure": 2.109,
             "mean_free_time": 0.1133}
for key, ref in reference.items():
    print(f"  {key:24s} {s[key]:.4f} +- {s[key + '_err']:.4f}   reference {ref}  ({100 * (s[key] / ref - 1):+.1f} %)")
PY
echo "results: $out/dsmc.end.results.xml and $out/dsmc.json"
