#!/usr/bin/env bash
# kill.sh BIN SRC WORK: SIGKILL a running driver at an arbitrary moment; every completed
# snapshot of its HDF5 file must read back.
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$bin/bin/sod" --case "$src/cases/sod/ci.toml" --set t_end=50 --set output.interval=0.002 \
  --set output.progress_seconds=0 --out "$work/run" >"$work/run.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  n=$(grep -c "GridType=\"Uniform\"" "$work/run/sod.xdmf" 2>/dev/null || true)
  [ "${n:-0}" -ge 3 ] && break
  sleep 0.1
done
sleep 0.37
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
"$bin/tests/snapshot_tool" readback "$work/run/sod.h5" 3
echo "kill.sh: ok"
