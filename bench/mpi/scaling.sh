#!/usr/bin/env bash
# bench/mpi/scaling.sh [RES] [T_END]: the explicit Taylor-Green vortex at RES^2 (default 256, to
# t = T_END, default 0.01) serially and on 1, 2 (and 4, oversubscribed) MPI ranks, one thread
# per rank, back to back. Prints per run: CPU seconds of all processes (/usr/bin/time %U+%S of
# the launcher, which waits for the ranks), the run's wall seconds, the time loop's wall
# seconds (summary statistics.integrator_wall_seconds), steps, and per rank the owned and halo
# particles, what one exchange sends, and the CPU seconds in the operator and in communication.
# docs/scaling.md quotes its output.
set -euo pipefail
res=${1:-256} t_end=${2:-0.01}
bin=$(cd "$(dirname "$0")/../.." && pwd)/build/bin
work=$(mktemp -d)
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
args=(--set resolution="$res" --set t_end="$t_end" --set integrator.method=explicit --summary-json)
row() {  # label, command...
  local label=$1
  shift
  /usr/bin/time -f "%U+%S" -o "$work/time" "$@" "${args[@]}" >"$work/json" 2>"$work/log"
  python3 - "$label" "$work" <<'PY'
import json, sys
label, work = sys.argv[1], sys.argv[2]
s = json.loads(open(work + "/json").read().strip().splitlines()[-1])
u, sy = open(work + "/time").read().strip().splitlines()[-1].split("+")
ranks = s.get("mpi", {}).get("per_rank", [])
print(f"{label:10s} cpu {float(u) + float(sy):7.2f} s  wall {s['wall_seconds']:7.2f} s  "
      f"loop {s['statistics']['integrator_wall_seconds']:7.2f} s  steps {s['statistics']['steps']}")
for r, v in enumerate(ranks):
    print(f"   rank {r}: {v['owned']:.0f} owned, {v['halo']:.0f} halo, sends {v['sent_per_exchange']:.0f}"
          f" to {v['peers']:.0f} peers; operator {v['compute_cpu_seconds']:.2f} CPU s,"
          f" communication {v['communication_cpu_seconds']:.2f} CPU s")
PY
}
echo "Taylor-Green ${res}^2 explicit to t = $t_end ($(nproc --all) cores; load $(cut -d' ' -f1-3 /proc/loadavg))"
row serial "$bin/taylor_green"
row "mpi -np 1" mpirun -np 1 "$bin/taylor_green"
row "mpi -np 2" mpirun -np 2 "$bin/taylor_green"
[ "${MLSALE_SCALING_NP4:-1}" = 0 ] || row "mpi -np 4" mpirun --oversubscribe -np 4 "$bin/taylor_green"
rm -rf "$work"
