#!/usr/bin/env bash
# Two outputs of one type in one state: the second needs a name, which becomes its section of the results
# and its prefix in the summary, is saved with the state and found by `edit --set Output[NAME]`. A clash of
# names is refused with one line naming the file, the element and the name, and nothing is written.
# Usage: output_names.sh <ricochet binary> <source dir>
set -euo pipefail
R=$1
source "$2/tests/support/cli_lib.sh"
enter_scratch

"$R" init --cells 3,3,3 --density 0.5 --seed 2 -o start.xml >/dev/null
REFUSED_STATUS=2 refused "a second Thermo without a name" "'Thermo'" '<Output type="Thermo">' "name 'Thermo'" "name=" -- \
    "$R" run start.xml --collisions 100 --add-output Thermo -o never.xml -q
[ ! -e never.xml ] && [ ! -e never.results.xml ] || fail "a refused run wrote files"

"$R" run start.xml --collisions 3000 --add-output Thermo:name=fine,block_collisions=500 -o end.xml --summary s.json -q
grep -q '<Section name="Thermo">' end.results.xml && grep -q '<Section name="fine">' end.results.xml ||
    fail "the results lack a section per output: $(grep Section end.results.xml)"
grep -q '"Thermo.temperature": ' s.json && grep -q '"fine.temperature": ' s.json || fail "summary keys: $(head -20 s.json)"
grep -q '"collisions": 3000' s.json || fail "the run's own keys changed"
# Same measurement, other blocks: the same temperature but for round-off in the block sums.
t1=$(sed -n 's/.*"Thermo.temperature": \([^,]*\),/\1/p' s.json) t2=$(sed -n 's/.*"fine.temperature": \([^,]*\),/\1/p' s.json)
awk -v a="$t1" -v b="$t2" 'BEGIN { d = a - b; exit !(a > 0 && d * d < 1e-24 * a * a) }' ||
    fail "the two Thermo outputs disagree on the temperature: $t1 $t2"
grep -q 'type="Thermo" block_collisions="500" steady_tolerance="0.02" name="fine"' end.xml || fail "the state does not save the name: $(grep Output end.xml)"
grep -q 'type="Thermo" block_collisions="0" steady_tolerance="0.02"/>' end.xml || fail "the first output gained attributes: $(grep Output end.xml)"

# Saved and continued: the same sections again; found by name for an edit.
"$R" run end.xml --collisions 1000 -o again.xml -q
grep -q '<Section name="fine">' again.results.xml || fail "the continued run lost the named section"
"$R" edit end.xml -o edited.xml --set 'Output[fine].block_collisions=200' >/dev/null
grep -q 'block_collisions="200" steady_tolerance="0.02" name="fine"' edited.xml && grep -q 'type="Thermo" block_collisions="0" steady_tolerance="0.02"/>' edited.xml ||
    fail "edit --set Output[fine] did not change the named output: $(grep Output edited.xml)"
"$R" edit end.xml -o removed.xml --remove-plugin fine >/dev/null
[ "$(grep -c '<Output ' removed.xml)" -eq 1 ] && ! grep -q 'name="fine"' removed.xml || fail "--remove-plugin fine"

# A file in which two outputs share a section.
sed 's/name="fine"/name="Thermo"/' end.xml >clash.xml
refused "a state with two sections named Thermo" "clash.xml" '<Outputs><Output type="Thermo">' "name 'Thermo'" -- \
    "$R" run clash.xml --collisions 10 -q
sed 's/name="fine"/name="run"/' end.xml >run.xml
refused "the run's own section" "run.xml" "name 'run'" -- "$R" run run.xml --collisions 10 -q

# A sweep file's output that clashes with the default one is refused before any task.
cat >sweep.xml <<'XML'
<Sweep>
  <Grid density="0.5" alpha="1" cells="3,3,3"/>
  <Runs count="1"/>
  <Length production="100"/>
  <Output type="Thermo" block_collisions="50"/>
</Sweep>
XML
refused "a sweep output clashing with Thermo" "sweep.xml" '<Output type="Thermo">' "name 'Thermo'" -- "$R" sweep sweep.xml --out sw -q
[ ! -e sw ] || fail "the refused sweep made its folder"
echo "ok: two outputs of one type side by side, names saved, clashes refused"
