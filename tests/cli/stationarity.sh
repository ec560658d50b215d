#!/usr/bin/env bash
# Averages are judged for stationarity (doc/observables.md, "Steady state"):
# - a sheared run straight from init (the study's box at rho = 0.9, alpha = 0.4) averages a start-up transient:
#   it is flagged not steady and its viscosities are withheld; with --equilibrate auto the start-up is found
#   and left out, and the viscosity is within 3 % of the published 0.643;
# - homogeneous cooling is reported as cooling, with a Haff time within 5 % of the Enskog prediction;
# - --continues-production does not hold an apparent start-up against a run (a sweep's later pieces), and
#   refuses --equilibrate;
# - examples/sweeps/small.xml reports viscosities at all four of its points;
# - a sweep judges its production as a whole: ten pieces, each steady, whose temperatures climb 2 % per
#   piece are not a steady task, and say why; the same pieces without the climb are.
# Usage: stationarity.sh <ricochet binary> <source dir>
set -euo pipefail
R=$1
SRC=$2
source "$SRC/tests/support/cli_lib.sh"
enter_scratch
value() { /usr/bin/env python3 -c "import json,sys; v=json.load(open(sys.argv[1])).get(sys.argv[2]); print('null' if v is None else v)" "$@"; }

"$R" init --cells 72,5,5 --density 0.9 --alpha 0.4 --shear-rate 1 --seed 1 -o s.xml.gz >/dev/null
"$R" run s.xml.gz --collisions 1e6 --summary plain.json -q  # 1e6 notation, as sweep files write it
[ "$(value plain.json steady_state)" = 0 ] || fail "a run from init is called steady: $(cat plain.json)"
[ "$(value plain.json viscosity_stress)" = null ] || fail "a transient's viscosity is reported"
grep -q "start-up transient" plain.json || fail "no word of the start-up: $(grep warning plain.json)"
"$R" run s.xml.gz --collisions 1000000 --equilibrate auto --summary auto.json >auto.out
[ "$(value auto.json steady_state)" = 1 ] || fail "--equilibrate auto: not steady: $(grep warning auto.json)"
python3 - <<'PY' || fail "--equilibrate auto: $(cat auto.out)"
import json
s = json.load(open("auto.json"))
assert s["discarded_collisions"] > 50000, s["discarded_collisions"]
assert s["averaged_collisions"] + s["discarded_collisions"] == 1000000
assert s["window_start_time"] > 0.5
for key in ("viscosity_stress", "viscosity_dissipation"):
    assert abs(s[key] / 0.643 - 1) < 0.03, (key, s[key])
PY
grep -q "start-up of [0-9]* collisions left out" auto.out || fail "the printed table does not show the window"
"$R" run s.xml.gz --collisions 1e6 --continues-production --summary continued.json -q
[ "$(value continued.json steady_state)" = 1 ] || fail "--continues-production: $(grep warning continued.json)"
[ "$(value continued.json viscosity_stress)" != null ] || fail "--continues-production withholds the viscosity"
status=0
"$R" run s.xml.gz --collisions 1000 --continues-production --equilibrate auto -q 2>err.txt || status=$?
[ $status = 2 ] && grep -q "exclude each other" err.txt || fail "--continues-production with --equilibrate: $status"

"$R" init --cells 8,8,8 --density 0.2 --alpha 0.9 --seed 3 -o hc.xml.gz >/dev/null
"$R" run hc.xml.gz --collisions 200000 --summary hc.json -q
python3 - <<'PY' || fail "homogeneous cooling: $(cat hc.json)"
import json
s = json.load(open("hc.json"))
assert s["cooling"] == 1 and s["steady_state"] == 0
assert "cooling" in s["warning"]
assert abs(s["haff_time"] / s["haff_time_enskog"] - 1) < 0.05, (s["haff_time"], s["haff_time_enskog"])
PY
"$R" init --cells 6,6,6 --density 0.5 --seed 3 -o el.xml.gz >/dev/null
"$R" run el.xml.gz --collisions 100000 -o el2.xml.gz -q
"$R" run el2.xml.gz --collisions 200000 --summary el.json -q
[ "$(value el.json cooling)" = 0 ] && [ "$(value el.json steady_state)" = 1 ] || fail "an elastic fluid: $(cat el.json)"

"$R" sweep "$SRC/examples/sweeps/small.xml" --out small --jobs 2 -q
"$R" sweep --table small >small.csv
python3 - <<'PY' || fail "examples/sweeps/small.xml: $(cat small.csv)"
import csv
rows = list(csv.DictReader(open("small.csv")))
assert len(rows) == 4, rows
for r in rows:
    assert r["viscosity_stress"] and r["viscosity_dissipation"], r
# the grid meets the reference table at two points, so its reference columns are not all empty
assert sum(1 for r in rows if r["viscosity_stress_reference"]) == 2, rows
PY

# Ten production pieces of one task; their summaries rewritten to a series that climbs (or not), then
# recombined as the sweep would combine them.
cat >pieces.xml <<'XML'
<Sweep>
  <Grid density="0.4" alpha="0.9" shear_rate="1" cells="6,3,3"/>
  <Runs count="1" first_seed="1"/>
  <Length equilibrate="5000" production="50000" snapshot_every="5000"/>
</Sweep>
XML
"$R" sweep pieces.xml --out pieces -q
task=$(ls -d pieces/tasks/*)
grep -c -- "--continues-production" "$task/log.txt" | grep -qx 9 || fail "the later pieces do not continue the production"
series() {  # series CLIMB: each piece steady, T = 1 + CLIMB * k +- 0.0005, p flat
    python3 - "$task" "$1" <<'PY'
import glob, json, sys
files = sorted(glob.glob(sys.argv[1] + "/segment-*.json"))[1:]  # the first piece is the equilibration
assert len(files) == 10, files
for k, f in enumerate(files):
    s = json.load(open(f))
    noise = 0.0005 * (-1) ** k
    s.update(steady_state=1, temperature=1 + float(sys.argv[2]) * k + noise, temperature_err=0.001,
             pressure=2 + 2 * noise, pressure_err=0.002)
    s.pop("warning", None)
    json.dump(s, open(f, "w"))
PY
    "$R" sweep --recombine pieces -q
}
series 0.02
[ "$(value "$task/result.json" steady_state)" = 0 ] || fail "a climbing production is called steady"
grep -q "pieces are not steady as a series.*temperature" "$task/result.json" || fail "no reason: $(cat "$task/result.json")"
series 0
[ "$(value "$task/result.json" steady_state)" = 1 ] || fail "a flat production: $(grep warning "$task/result.json")"
echo "ok"
