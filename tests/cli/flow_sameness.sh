#!/usr/bin/env bash
# flow_sameness.sh BIN SRC WORK: the general flow driver on cases/flow/cavity_ci.toml gives the
# cavity driver's run on cases/cavity/ci.toml bit for bit (every snapshot, every field): the case
# file expresses the same FlowCase, so nothing but the description differs. integrator.method =
# auto picks the steady solve for both (the default consistent_conservative areas conserve mass,
# docs/steady.md). Then the steady solve of the same file with closed areas converges.
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$bin/bin/cavity" --case "$src/cases/cavity/ci.toml" --out "$work/cavity" >"$work/cavity.log"
"$bin/bin/flow" --case "$src/cases/flow/cavity_ci.toml" --out "$work/flow" --check >"$work/flow.log"
grep -E "^steady state: converged" "$work/flow.log"
"$bin/tests/snapshot_tool" compare "$work/cavity/cavity.h5" "$work/flow/flow.h5" 0
"$bin/bin/flow" --case "$src/cases/flow/cavity_ci.toml" --set integrator.method=steady \
  --set scheme.area=closed --out "$work/flow_steady" --check | grep -E "^steady state: converged"
echo "flow_sameness.sh: ok"
