#!/usr/bin/env bash
# steady_sameness.sh BIN SRC WORK CASE: the steady solve (integrator.method = steady) and a time
# march (explicit) of the same small case must end in the same state: velocity, density and
# pressure within 1e-6 of their largest values. The march stops when the velocity changes by less
# than 1e-8 of itself per unit time. Measured 22 Dec 2026, largest differences over the largest
# value:
#   cavity    16^2, Re 100, closed areas: velocity 8.0e-9, density 1.3e-10, pressure 7.4e-9
#             (march: 7677 steps to t = 34.2, 11.1 CPU s; solve: 16 iterations, 0.21 s)
#   cylinder  resolution 10, Re 20, far field 6.6 D (434 particles): velocity 1.6e-8, density
#             1.1e-7, pressure 2.4e-8 (march: 4537 steps to t = 37.1, 11.5 CPU s; solve: 30
#             iterations)
set -euo pipefail
bin=$1 src=$2 work=$3 case=$4
rm -rf "$work" && mkdir -p "$work/march" "$work/steady"
case $case in
  cavity) common=(--case "$src/cases/cavity/ci.toml" --set scheme.area=closed) ;;
  cylinder) common=(--case "$src/cases/cylinder/ci.toml" --set far_field_radius=6 --set t_end=200) ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
common+=(--force)
"$bin/bin/$case" "${common[@]}" --set steady.tolerance=1e-8 --set t_end=200 \
  --set integrator.method=explicit --out "$work/march" >"$work/march.log" 2>&1
"$bin/bin/$case" "${common[@]}" --set integrator.method=steady \
  --out "$work/steady" >"$work/steady.log" 2>&1
grep -E "^steady state at t" "$work/march.log"
grep -E "^steady state: converged in [0-9]+ iterations" "$work/steady.log"
h5ls "$work/steady/$case.h5/series" | grep -E "^steady_residual_history "
"$bin/tests/snapshot_tool" compare_states "$work/march/$case.h5" "$work/steady/$case.h5" 1e-6 \
  velocity density pressure
echo "steady_sameness.sh $case: ok"
