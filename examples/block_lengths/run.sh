#!/usr/bin/env bash
# Is an error bar converged in the block length? Three Thermo outputs in one run, told apart by their names,
# average the same collisions in blocks of 2 000, 20 000 and 200 000 collisions; the standard error of Z
# from each is printed beside Z. Block averaging is honest once blocks are longer than the correlation
# time: the error then stops growing with the block length (short blocks underestimate it).
# Environment: RICOCHET (default ../../build/apps/ricochet), OUT (default ./out), DENSITY (0.5), COLLISIONS (2000000).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}" collisions="${COLLISIONS:-2000000}"
mkdir -p "$out"
"$ricochet" init --cells 7,7,7 --density "${DENSITY:-0.5}" --seed 1 -o "$out/start.xml.gz" >/dev/null
"$ricochet" run "$out/start.xml.gz" --collisions 200000 -o "$out/equilibrated.xml.gz" --quiet
"$ricochet" run "$out/equilibrated.xml.gz" --collisions "$collisions" -o "$out/end.xml.gz" --quiet \
    --summary "$out/summary.json" --add-output Thermo:name=blocks_2k,block_collisions=2000 \
    --add-output Thermo:name=blocks_20k,block_collisions=20000 \
    --add-output Thermo:name=blocks_200k,block_collisions=200000
python3 - "$out/summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(f"{'output':<12} {'block':>8} {'Z':>9} {'error of Z':>11}")
for name, block in (("blocks_2k", 2000), ("blocks_20k", 20000), ("blocks_200k", 200000), ("Thermo", None)):
    z, e = d[f"{name}.compressibility_factor"], d[f"{name}.compressibility_factor_err"]
    print(f"{name:<12} {block or 'default':>8} {z:9.4f} {e:11.5f}")
PY
