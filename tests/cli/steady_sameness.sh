#!/usr/bin/env bash
# steady_sameness.sh BIN SRC WORK: the steady solve (integrator.method = steady) and a time march
# of the same 16^2 cavity (the same discrete operator, scheme.area = closed) to a tight
# steady-state criterion must end in the same state: velocity, density and pressure within
# 1e-6 of their largest values (measured 22 Dec 2026: velocity 8.0e-9, density 1.3e-10,
# pressure 7.4e-9 of max; the march takes 7677 steps to t = 34.2, the solve 11 iterations). The
# march stops when the velocity changes by less than 1e-8 of itself per unit time.
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/march" "$work/steady"
common=(--case "$src/cases/cavity/ci.toml" --set scheme.area=closed --check --force)
"$bin/bin/cavity" "${common[@]}" --set steady.tolerance=1e-8 --set t_end=200 --set integrator.method=explicit \
  --out "$work/march" >"$work/march.log" 2>&1
"$bin/bin/cavity" "${common[@]}" --set integrator.method=steady \
  --out "$work/steady" >"$work/steady.log" 2>&1
grep -E "^steady state at t" "$work/march.log"
grep -E "^steady state: converged in [0-9]+ iterations" "$work/steady.log"
h5ls "$work/steady/cavity.h5/series" | grep -E "^steady_residual_history "
"$bin/tests/snapshot_tool" compare_states "$work/march/cavity.h5" "$work/steady/cavity.h5" 1e-6 \
  velocity density pressure
echo "steady_sameness.sh: ok"
