#!/usr/bin/env bash
# The TC model's bias where nothing collapses: at cells of the study's grid (72x5x5, N = 7200, shear rate 1),
# one equilibrated state is continued twice, with tc = 0 and with tc = FRACTION x its mean free time (the
# default of `run --on-collapse tc`), and the viscosities compared with their errors. Prints a Markdown table
# (doc/accuracy.md, "The TC model's bias").
# Usage: scripts/tc_bias.sh [BUILD_DIR] [EQUILIBRATE] [PRODUCTION] [FRACTION]   (defaults: build 1e6 2e6 1e-4)
set -euo pipefail
R=$(cd "${1:-build}" && pwd)/apps/ricochet
EQ=${2:-1e6} PROD=${3:-2e6} FRACTION=${4:-1e-4}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
value() { python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(s[sys.argv[2]])" "$@"; }
echo "| ρ | α | t_c | η* stress, t_c = 0 | η* stress, TC | difference / error | η* dissipation, t_c = 0 | η* dissipation, TC | difference / error |"
echo "|---|---|---|---|---|---|---|---|---|"
for point in "0.4 0.4" "0.7 0.7" "0.9 0.4" "0.9 0.9"; do
    set -- $point
    "$R" init --cells 72,5,5 --density "$1" --alpha "$2" --shear-rate 1 --seed 11 -o s.xml.gz >/dev/null
    "$R" run s.xml.gz --collisions "$EQ" --equilibrate auto -o e.xml.gz --summary e.json -q 2>/dev/null
    tc=$(python3 -c "print('%.3g' % ($FRACTION * $(value e.json mean_free_time)))")
    "$R" run e.xml.gz --collisions "$PROD" --summary off.json -q 2>/dev/null
    "$R" edit e.xml.gz -o tc.xml.gz --set Interaction.tc="$tc" >/dev/null
    "$R" run tc.xml.gz --collisions "$PROD" --summary on.json -q 2>/dev/null
    python3 - "$1" "$2" "$tc" <<'PY'
import json, math, sys
off, on = json.load(open("off.json")), json.load(open("on.json"))
cells = [sys.argv[1], sys.argv[2], sys.argv[3]]
for key in ("viscosity_stress", "viscosity_dissipation"):
    a, ea, b, eb = off[key], off[key + "_err"], on[key], on[key + "_err"]
    cells += ["%.4f ± %.4f" % (a, ea), "%.4f ± %.4f" % (b, eb), "%+.1f" % ((b - a) / math.hypot(ea, eb))]
print("| " + " | ".join(cells) + " |")
PY
done
