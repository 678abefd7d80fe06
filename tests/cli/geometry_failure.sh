#!/usr/bin/env bash
# geometry_failure.sh BIN WORK: a Lagrangian Sod tube with a small smoothing length (h/dx = 1): the
# particles at the contact spread apart until an MLS moment matrix is singular inside a
# right-hand side. The run must stop with exit code 4,
# name the particle, the time and the step, and leave its last good state readable (the
# stability suite's finding: bench/stability, docs/stability.md).
set -euo pipefail
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
set +e
"$bin/bin/sod" --set resolution=100 --set scheme.transport=lagrangian --set scheme.h_over_dx=1.0 \
  --set scheme.area=antisymmetric \
  --set output.progress_seconds=0 --out "$work/run" >"$work/run.log" 2>&1
rc=$?
set -e
cat "$work/run.log"
[ "$rc" -eq 4 ]
grep -E "particle [0-9]+ at .*singular MLS moment matrix.*\(during the step from t = [0-9.e+-]+, step [0-9]+\)" "$work/run.log"
grep -E "last good state \(t = .*\) written to" "$work/run.log"
"$bin/tests/snapshot_tool" readback "$work/run/sod.h5" 2
echo "geometry_failure.sh: ok"
