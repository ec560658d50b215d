#!/usr/bin/env bash
# "Model only what a scene requires": an elastic periodic scene must not pay for shear, inelasticity (TC model,
# collapse detection) or output plugins. Compares, at N = 32000 (FCC 20^3, phi = 0.45, elastic, periodic):
#   1. this build against a build of the code before TC and collapse detection existed (BASE), both with no
#      output, interleaved, best of ROUNDS (ricochet_bench: collisions per CPU second of its own process);
#   2. this build with the default Thermo output against no output;
#   3. the inelastic path (alpha = 0.9, periodic: homogeneous cooling) with collapse detection on (default),
#      with it off (collapse_collisions = 0), with TC on, and in the base build (ricochet run, CPU seconds);
#   4. that an elastic run takes no inelastic code path: the same start run by both builds ends in identical
#      particles (positions, velocities, times, counters, byte for byte in the state file).
#
#   bench/extremes_model_cost.sh NEW_BUILD_DIR BASE_BUILD_DIR [ROUNDS]
# (env: INELASTIC_COLLISIONS, default 10^6; NEW_RICOCHET, another ricochet program than NEW_BUILD_DIR's;
#  SKIP_BENCH=1 skips parts 1-2)
# e.g. build the base with: git archive <commit> | tar -x -C /tmp/base && cmake -S /tmp/base -B /tmp/base/build
#      -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/base/build --target ricochet_bench ricochet
set -euo pipefail
new="$1"; base="$2"; rounds="${3:-3}"; m="${INELASTIC_COLLISIONS:-1000000}"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cpu() { /usr/bin/time -f "%U %S" -o "$work/t" "$@" > /dev/null 2>&1; awk '{print $1 + $2}' "$work/t"; }
rate() { "$1" --cells 20 --phi 0.45 --equilibrate 5 --collisions 10 --per-particle --repeat 1 "${@:2}" |
         awk '/^run / {for (i = 1; i <= NF; i++) if ($i == "Mcoll/s") {print $(i-1); exit}}'; }

echo "## 1-2. elastic periodic N = 32000: Mcoll per CPU second (ricochet_bench), $rounds interleaved rounds"
[ -n "${SKIP_BENCH:-}" ] || for k in $(seq "$rounds"); do
  echo "round $k: base $(rate "$base/bench/ricochet_bench" --no-output)  new $(rate "$new/bench/ricochet_bench" --no-output)  new+Thermo $(rate "$new/bench/ricochet_bench")"
done

echo "## 3. inelastic alpha = 0.9, periodic N = 32000 from the same melted start, $m collisions: CPU seconds"
R="${NEW_RICOCHET:-$new/apps/ricochet}"
"$R" init --cells 20,20,20 --density 0.8594 --alpha 0.9 --seed 3 -o "$work/s.xml.gz" > /dev/null
"$R" run "$work/s.xml.gz" --collisions 200000 -q -o "$work/m.xml.gz"
"$R" edit "$work/m.xml.gz" -o "$work/off.xml.gz" --set Interaction.collapse_collisions=0 > /dev/null
"$R" edit "$work/m.xml.gz" -o "$work/tc.xml.gz" --set Interaction.tc=1e-5 > /dev/null
# The base build reads the state without the new attributes.
zcat "$work/off.xml.gz" | sed 's/ tc="0" collapse_collisions="0" collapse_window="1e-07"//' | gzip > "$work/base.xml.gz"
for k in $(seq "$rounds"); do
  echo "round $k: detection on $(cpu "$R" run "$work/m.xml.gz" --collisions "$m" -q)  off $(cpu "$R" run "$work/off.xml.gz" --collisions "$m" -q)  TC $(cpu "$R" run "$work/tc.xml.gz" --collisions "$m" -q)  base $(cpu "$base/apps/ricochet" run "$work/base.xml.gz" --collisions "$m" -q)"
done

echo "## 4. elastic: identical trajectories in both builds"
"$R" init --cells 20,20,20 --density 0.8594 --seed 9 -o "$work/e.xml.gz" > /dev/null
zcat "$work/e.xml.gz" | sed 's/ tc="0" collapse_collisions="1000" collapse_window="1e-07"//' | gzip > "$work/ebase.xml.gz"
"$R" run "$work/e.xml.gz" --collisions 1000000 -q -o "$work/e.new.xml.gz"
"$base/apps/ricochet" run "$work/ebase.xml.gz" --collisions 1000000 -q -o "$work/e.base.xml.gz"
particles() { zcat "$1" | sed -n '/<Particles/,/<\/Particles>/p'; }
if cmp -s <(particles "$work/e.new.xml.gz") <(particles "$work/e.base.xml.gz"); then
  echo "identical particles after 10^6 elastic collisions (new and base builds)"
else
  echo "DIFFERENT particles after 10^6 elastic collisions"; exit 1
fi
