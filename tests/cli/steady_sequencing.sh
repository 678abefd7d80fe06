#!/usr/bin/env bash
# steady_sequencing.sh BIN SRC WORK: grid sequencing with the steady solve. A 12^2 cavity solved
# for its steady state seeds the 16^2 one (initial_from), which must converge in fewer
# iterations than from rest and pass its Ghia check (measured 22 Dec 2026: 16 iterations from
# rest, fewer from the 12^2 state).
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/coarse" "$work/fine" "$work/rest"
common=(--case "$src/cases/cavity/ci.toml" --set scheme.area=closed --set integrator.method=steady
  --force)
"$bin/bin/cavity" "${common[@]}" --set resolution=12 --out "$work/coarse" >"$work/coarse.log" 2>&1
"$bin/bin/cavity" "${common[@]}" --check --out "$work/rest" >"$work/rest.log" 2>&1
"$bin/bin/cavity" "${common[@]}" --check --set initial_from="$work/coarse/cavity.h5" \
  --out "$work/fine" >"$work/fine.log" 2>&1
grep -E "^initial state interpolated from" "$work/fine.log"
rest=$(sed -nE 's/^steady state: converged in ([0-9]+) iterations.*/\1/p' "$work/rest.log")
fine=$(sed -nE 's/^steady state: converged in ([0-9]+) iterations.*/\1/p' "$work/fine.log")
echo "iterations: from rest $rest, from the 12^2 state $fine"
[ -n "$rest" ] && [ -n "$fine" ] && [ "$fine" -lt "$rest" ]
echo "steady_sequencing.sh: ok"
