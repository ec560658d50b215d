#!/usr/bin/env bash
# Collision statistics of hard spheres against the uncorrelated (Maxwell, Poisson) references.
# Default: elastic, N = 1372, n sigma^3 = 0.5 (every distribution should sit on its reference except the
# time for n > 1 collisions and the free path, which show the correlations of a dense fluid).
# Other state points: DENSITY=0.9 ALPHA=0.4 SHEAR=1 ./run.sh (sheared: a Lees-Edwards box, for which init
# picks cells, with stencils from n sigma^3 = 0.6). Writes $OUT/*.results.xml, CSV files, a trajectory and PNG figures.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ricochet="${RICOCHET:-$here/../../build/apps/ricochet}"
out="${OUT:-$here/out}"
density="${DENSITY:-0.5}" alpha="${ALPHA:-1}" shear="${SHEAR:-0}" collisions="${COLLISIONS:-2000000}"
mkdir -p "$out"
"$ricochet" init --cells 7,7,7 --density "$density" --alpha "$alpha" --shear-rate "$shear" --seed 1 -o "$out/start.xml.gz"
"$ricochet" run "$out/start.xml.gz" --collisions 300000 -o "$out/equilibrated.xml.gz" --quiet
# --force: a second invocation replaces the CSV files and the trajectory of the first.
"$ricochet" run "$out/equilibrated.xml.gz" --collisions "$collisions" -o "$out/end.xml.gz" --force \
    --add-output "VelocityDistribution:interval=1,csv_prefix=$out/" \
    --add-output "CollisionAngles:csv_prefix=$out/" \
    --add-output "EnergyLoss:csv_prefix=$out/" \
    --add-output "CollisionTimes:n=1;5;10,csv_prefix=$out/" \
    --add-output "Trajectory:file=$out/trajectory.xyz.gz,interval=10"
"$ricochet" plot "$out/end.results.xml" -o "$out"
echo "results: $out/end.results.xml, CSV files $out/<Plugin>_<table>.csv, trajectory $out/trajectory.xyz.gz"
