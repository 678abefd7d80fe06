#!/usr/bin/env bash
# failure.sh BIN SRC WORK: a run driven unstable (fixed step far above the CFL limit) must stop
# with exit code 5, name the cause, time, step and particle, and leave its last good state in a
# readable file (docs/exit-codes.md).
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
set +e
"$bin/bin/isentropic_vortex" --case "$src/cases/isentropic_vortex/ci.toml" \
  --set integrator.fixed_dt=0.5 --set output.interval=0.5 --out "$work/run" >"$work/run.log" 2>&1
rc=$?
set -e
cat "$work/run.log"
[ "$rc" -eq 5 ]
grep -E "failed in step [0-9]+ from t = .*non-positive or non-finite (pressure|density) at particle [0-9]+ \(position" "$work/run.log"
grep -E "last good state \(t = .*\) written to" "$work/run.log"
"$bin/tests/snapshot_tool" readback "$work/run/isentropic_vortex.h5" 2
echo "failure.sh: ok"
