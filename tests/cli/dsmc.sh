#!/usr/bin/env bash
# DSMC of the Enskog equation through the command line: the three commands of doc/dsmc.md at a small size, the JSON
# summary's keys, and exact continuation (2k collisions in one run vs k + k, and by --time) compared by cmp.
# Usage: dsmc.sh <ricochet binary> <source dir>
set -euo pipefail
R=$1
source "$2/tests/support/cli_lib.sh"
enter_scratch

"$R" init --dsmc --samples 500 --density 0.9 --alpha 0.4 --shear-rate 1 --seed 3 -o dsmc.xml.gz >init.out
grep -q "N = 500" init.out || fail "init: unexpected report: $(cat init.out)"
"$R" run dsmc.xml.gz --collisions 100000 -o dsmc.steady.xml.gz -q
"$R" run dsmc.steady.xml.gz --collisions 300000 --summary dsmc.json -q
"$R" check dsmc.steady.xml.gz >/dev/null || fail "ricochet check refuses a DSMC state"
xmllint --noout --schema "$2/schemas/ricochet.xsd" dsmc.steady.xml.gz 2>/dev/null || fail "DSMC state does not validate"
python3 - dsmc.json <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
scalars = ["temperature", "v2_ratio_yx", "v2_ratio_zx", "pressure", "compressibility_factor", "viscosity_stress",
           "viscosity_dissipation", "normal_stress_in_plane", "normal_stress_out_of_plane", "mean_free_time",
           "mean_free_path", "energy_loss_per_collision"]
missing = [k for k in scalars + ["v2", "pressure_tensor", "steady_state", "collisions", "collisions_per_second"] if k not in s]
assert not missing, f"summary lacks {missing}"
for k in scalars:
    assert isinstance(s[k], (int, float)) and math.isfinite(s[k]), f"{k} = {s[k]!r}"
    assert isinstance(s[k + "_err"], (int, float)) and 0 <= s[k + "_err"] < abs(s[k]), f"{k}_err = {s[k + '_err']!r}"
assert s["collisions"] == 300000, s["collisions"]
assert s["steady_state"] == 1, s
# Smoke-test values (N = 500; the validation suite has the precise ones): eta* ~ 0.57, T* ~ 0.083.
assert abs(s["viscosity_stress"] / s["viscosity_dissipation"] - 1) < 0.02, s
assert 0.5 < s["viscosity_stress"] < 0.64, s["viscosity_stress"]
assert 0.07 < s["temperature"] < 0.1, s["temperature"]
PY

# Exact continuation: collisions (a run may stop in the middle of a DSMC step) and simulated time.
"$R" run dsmc.steady.xml.gz --collisions 40000 -o one.xml.gz -q
"$R" run dsmc.steady.xml.gz --collisions 20000 -o half.xml.gz -q
"$R" run half.xml.gz --collisions 20000 -o two.xml.gz -q
cmp one.xml.gz two.xml.gz || fail "40000 DSMC collisions in one run and in two differ"
t=$(python3 -c "import gzip,re; c=re.search(r'<Clock[^>]*>', gzip.open('dsmc.steady.xml.gz','rt').read()).group(0); g=lambda k: float(re.search(k+r'=\"([^\"]+)\"', c).group(1)); print(g('time_origin') + g('now'))")
"$R" run dsmc.steady.xml.gz --time "$(python3 -c "print($t + 30)")" -o t-one.xml.gz -q
"$R" run dsmc.steady.xml.gz --time "$(python3 -c "print($t + 12.5)")" -o t-two.xml.gz -q
"$R" run t-two.xml.gz --time "$(python3 -c "print($t + 30)")" -o t-two.xml.gz -q
cmp t-one.xml.gz t-two.xml.gz || fail "DSMC run by --time in one go and in two differ"

# Refusals with clear messages.
if "$R" init --dsmc --cells 3,3,3 -o bad.xml.gz 2>err.txt; then fail "--dsmc --cells accepted"; fi
grep -q "dsmc" err.txt || fail "unclear message: $(cat err.txt)"
if "$R" init --samples 10 -o bad.xml.gz 2>err.txt; then fail "--samples without --dsmc accepted"; fi
echo "ok: DSMC init/run/summary, exact continuation"
