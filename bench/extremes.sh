#!/usr/bin/env bash
# Long versions of the extremes stress suite (tests/extremes/, ctest -L extremes), too long for CI.
# Each case prints one line: what ran, how it ended (completed / exit status and diagnosis), the key figure.
#
#   bench/extremes.sh [-r path/to/ricochet] [-b path/to/ricochet_bench] [-w workdir] [case ...]
#
# Cases (default: all; each can be run alone):
#   restitution  alpha in {0, 0.05, 0.1, 0.2} sheared at n = 0.4 and 0.9, N = 7200, 10^6 collisions,
#                without and with the TC model (tc = 1e-5): collapse diagnosed (exit 4) or completed
#   density      n = 1.0, 1.05 and the FCC crystal at 1.2 (N = 32000, 10^7 collisions), n = 0.001 (N = 4000)
#   strain       strain gamma_dot t = 10^6 (STRAIN=...) in a small dilute sheared box (N = 64, n = 0.01,
#                alpha = 0.5): collisions per unit strain in the first and the last tenth
#   drift        elastic energy drift over 10^8 collisions (DRIFT_COLLISIONS=...), N = 32000, n = 0.5,
#                relative drift per collision
#   large        N = 10^6 (FCC 63^3) elastic, one collision per particle, with ricochet_bench
#   billion      10^9 collisions (BILLION=...) of elastic N = 32000 at n = 0.9 (BILLION_DENSITY=...; neighbour
#                lists, the fastest case): no loss of time precision (rebasing), energy drift
#
# CPU seconds on the 2-core machine of doc/accuracy.md (Extremes section): restitution ~10 min, density ~8 min,
# strain ~15 min at 10^6, drift ~6 min, large ~1 min, billion ~1 h.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
R="$root/build/apps/ricochet"
B="$root/build/bench/ricochet_bench"
work="${TMPDIR:-/tmp}/ricochet-extremes-bench"
while getopts "r:b:w:" opt; do
  case $opt in r) R="$OPTARG" ;; b) B="$OPTARG" ;; w) work="$OPTARG" ;; *) exit 2 ;; esac
done
shift $((OPTIND - 1))
cases=("${@:-restitution density strain drift large billion}")
mkdir -p "$work" && cd "$work" || exit 1

json() { python3 -c "import json,sys; d=json.load(open('$1')); print(d.get('$2'))"; }

# run LABEL START COLLISIONS [run options...]: prints the outcome
outcome() {
  local label="$1" start="$2" n="$3"; shift 3
  local t0=$SECONDS
  "$R" run "$start" --collisions "$n" -q -o "$label.end.xml.gz" --summary "$label.json" "$@" 2> "$label.err"
  local status=$?
  local what="completed"
  [ $status -eq 4 ] && what="collapse diagnosed: $(grep -o 'particle [0-9]* (last partner [0-9]*) at ([^)]*), t = [0-9.e+-]*' "$label.err" | head -1)"
  [ $status -ne 0 ] && [ $status -ne 4 ] && what="FAILED (exit $status): $(tail -1 "$label.err")"
  local check; check=$("$R" check "$label.end.xml.gz" 2>&1 | tail -1)
  printf '%-34s %-10s %s | collisions %s, t %s, T %s | %s | %ds\n' "$label" "exit $status" "$what" \
    "$(json "$label.json" collisions)" "$(json "$label.json" sim_time)" "$(json "$label.json" temperature)" "$check" $((SECONDS - t0))
}

for c in ${cases[*]}; do
  case $c in
  restitution)
    for a in 0 0.05 0.1 0.2; do for d in 0.4 0.9; do
      "$R" init --cells 72,5,5 --density $d --alpha $a --shear-rate 1 --seed 2 -o r.xml.gz > /dev/null
      outcome "alpha${a}_n${d}" r.xml.gz 1000000
      "$R" edit r.xml.gz -o rtc.xml.gz --set Interaction.tc=1e-5 > /dev/null
      outcome "alpha${a}_n${d}_tc1e-5" rtc.xml.gz 1000000
    done; done ;;
  density)
    for d in 1.0 1.05 1.2; do
      "$R" init --cells 20,20,20 --density $d --seed 3 -o d.xml.gz > /dev/null
      outcome "dense_n$d" d.xml.gz 10000000
      echo "    Z = $(json dense_n$d.json compressibility_factor), mean free time $(json dense_n$d.json mean_free_time)"
    done
    "$R" init --cells 10,10,10 --density 0.001 --seed 3 -o dl.xml.gz > /dev/null
    outcome "dilute_n0.001" dl.xml.gz 1000000
    echo "    mean free time $(json dilute_n0.001.json mean_free_time) (Boltzmann 1/(4 sqrt(pi) n) = 141.0)" ;;
  strain)
    strain=${STRAIN:-1000000}
    "$R" init --cells 4,2,2 --density 0.01 --alpha 0.5 --shear-rate 1 --seed 6 -o st.xml.gz > /dev/null
    tenth=$(python3 -c "print($strain/10)")
    "$R" run st.xml.gz --time "$tenth" -q -o st1.xml.gz 2> /dev/null
    "$R" run st1.xml.gz --time "$(python3 -c "print(2*$strain/10)")" -q -o st2.xml.gz --summary first.json
    "$R" run st2.xml.gz --time "$(python3 -c "print(9*$strain/10)")" -q -o st9.xml.gz 2> /dev/null
    "$R" run st9.xml.gz --time "$strain" -q -o st10.xml.gz --summary last.json
    python3 - <<EOF
import json
f, l = json.load(open("first.json")), json.load(open("last.json"))
rf, rl = f["collisions"] / f["run_time"], l["collisions"] / l["run_time"]
print(f"strain {float('$strain'):.0e}: collisions per unit strain {rf:.4f} (first tenth after the start-up), "
      f"{rl:.4f} (last tenth): ratio {rl / rf:.4f}; final t = {l['sim_time']!r}")
EOF
    "$R" check st10.xml.gz ;;
  drift)
    n=${DRIFT_COLLISIONS:-100000000}
    "$R" init --cells 20,20,20 --density 0.5 --seed 4 -o e.xml.gz > /dev/null
    outcome "elastic_drift" e.xml.gz "$n"
    python3 -c "import json; d=json.load(open('elastic_drift.json')); c=d['energy_relative_change']; print(f'    relative energy change {c:.3e} over {d[\"collisions\"]:.0f} collisions: {c / d[\"collisions\"]:.2e} per collision')" ;;
  large)
    "$B" --cells 63 --phi 0.45 --equilibrate 1 --collisions 1 --per-particle --repeat 1 --no-output ;;
  billion)
    n=${BILLION:-1000000000}
    "$R" init --cells 20,20,20 --density "${BILLION_DENSITY:-0.9}" --seed 5 -o b.xml.gz > /dev/null
    outcome "billion" b.xml.gz "$n"
    python3 -c "import json; d=json.load(open('billion.json')); print(f'    relative energy change {d[\"energy_relative_change\"]:.3e}, t = {d[\"sim_time\"]!r}, mean free time {d[\"mean_free_time\"]}')" ;;
  *) echo "unknown case $c"; exit 2 ;;
  esac
done
