#!/usr/bin/env bash
# signal.sh BIN SRC WORK SIGNAL: a long sod run gets SIGNAL about 1 s after its first snapshot;
# it must exit with code 6 and a message, leave a file whose snapshots all read back (the last
# one the checkpoint), and a restart from that checkpoint must run to the end.
set -euo pipefail
set -m  # job control: the background run gets SIGINT like a foreground one would
bin=$1 src=$2 work=$3 sig=$4
rm -rf "$work" && mkdir -p "$work"
sod="$bin/bin/sod"
tool="$bin/tests/snapshot_tool"
"$sod" --case "$src/cases/sod/ci.toml" --set t_end=50 --set output.progress_seconds=0 \
  --out "$work/run" >"$work/run.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ -f "$work/run/sod.xdmf" ] && grep -q Grid "$work/run/sod.xdmf" 2>/dev/null && break
  sleep 0.1
done
sleep 1
kill -s "$sig" "$pid"
set +e
wait "$pid"
rc=$?
set -e
cat "$work/run.log"
echo "signal.sh: exit status $rc"
[ "$rc" -eq 6 ]
grep -E "interrupted by SIG$sig at t = .*checkpoint written to .*sod.h5" "$work/run.log"
"$tool" readback "$work/run/sod.h5" 2
t=$(sed -nE 's/.*interrupted by SIG[A-Z]+ at t = ([0-9.e+-]+).*/\1/p' "$work/run.log")
t_end=$(awk -v t="$t" 'BEGIN { printf "%.17g", t + 0.005 }')
"$sod" --restart "$work/run/sod.h5" --set t_end="$t_end" --set output.progress_seconds=0 \
  --out "$work/restart" | grep -E "^restart from|^run:"
echo "signal.sh: ok"
