#!/usr/bin/env bash
# bench/three_d/million.sh [N...]: the 3D Beltrami flow (degree 1 lattice, Re 10, Mach 0.1, the
# default areas and the viscous term, explicit) on N^3 particles for three fixed steps of
# 1e-4 (below the explicit limits at 100^3, ~1.8e-4 viscous and ~8e-4 advective), one thread; prints the CPU seconds and the
# peak resident memory (/usr/bin/time) of each run and the slope in kB a particle between them.
# Default N: 32 64 100 (100^3 = 10^6 particles, ~16 GB). It checks `free` first and skips a run
# whose estimate (17 kB a particle + 0.1 GB) leaves less than 4 GB of the machine's available
# memory (other engineers share it), and stops a run (reported as stopped) when the machine's
# available memory falls below 3 GB while it runs. Outputs go to out/three_d/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${MLSALE_BUILD_DIR:-$here/build}/bin"
out="$here/out/three_d"
mkdir -p "$out"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(32 64 100)
prev_n=0
prev_kb=0
for N in "${sizes[@]}"; do
  n=$((N * N * N))
  need_kb=$((n * 17 + 100000))
  avail_kb=$(awk '/MemAvailable/ {print $2}' /proc/meminfo)
  if [ $((avail_kb - need_kb)) -lt 4000000 ]; then
    echo "N=$N: skipped, needs ~$((need_kb / 1000)) MB, $((avail_kb / 1000)) MB available"
    continue
  fi
  "/usr/bin/time" -f "%U %S %M %e" -o "$out/time_$N" "$bin/beltrami" \
    --case "$here/cases/beltrami/default.toml" --set resolution="$N" \
    --set integrator.method=explicit --set integrator.fixed_dt=1e-4 --set t_end=3e-4 \
    --set output.progress_seconds=60 --out "$out/r$N" --force --summary-json \
    >"$out/summary_$N.json" 2>"$out/log_$N" &
  run=$!
  stopped=0
  while kill -0 "$run" 2>/dev/null; do
    if [ "$(awk '/MemAvailable/ {print $2}' /proc/meminfo)" -lt 3000000 ]; then
      pkill -P "$run" || true  # the solver under /usr/bin/time
      stopped=1
    fi
    sleep 2
  done
  status=0
  wait "$run" || status=$?
  if [ "$stopped" = 1 ]; then
    echo "N=$N: stopped, the machine's available memory fell below 3 GB"
    continue
  elif [ "$status" != 0 ]; then
    echo "N=$N: failed with status $status ($out/log_$N)"
    continue
  fi
  read -r user sys peak wall <"$out/time_$N"
  steps=$(grep -o '"steps": *[0-9]*' "$out/summary_$N.json" | head -1 | grep -o '[0-9]*$' || echo "?")
  line="N=$N particles=$n steps=$steps cpu_s=$(echo "$user + $sys" | bc) wall_s=$wall peak_rss_MB=$((peak / 1000))"
  if [ "$prev_n" -gt 0 ]; then
    line="$line slope_kB_per_particle=$(echo "scale=2; ($peak - $prev_kb) / ($n - $prev_n)" | bc)"
  fi
  echo "$line"
  prev_n=$n
  prev_kb=$peak
done
