#!/usr/bin/env bash
# bench/threads/threads.sh [RUN...]: wall time and CPU time of the same run on one and on two
# OpenMP threads, alternately, twice each (1, 2, 1, 2), for the thread-scaling table of
# docs/performance.md. Run it on an idle machine: a busy core makes every OpenMP barrier wait
# for it, and then the two-thread wall time measures the other jobs.
#   runs: rhs (bench_rhs, 2D, 10^4-10^5 particles), tg32, tg128, imex (Taylor-Green IMEX at 10^5
#         particles, 4 fixed steps), cav64 (default cavity: the steady solve), cyl20 (default
#         cylinder, Re 20, resolution 20)   (default: all)
# OMP_WAIT_POLICY defaults to PASSIVE, as ./mlsale sets it; set it to ACTIVE to compare.
# Prints: run threads wall_s cpu_s (from /usr/bin/time).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${MLSALE_BUILD_DIR:-$here/build}/bin"
out="$here/out/threads"
mkdir -p "$out"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
declare -A cmd=(
  [tg32]="taylor_green --case cases/taylor_green/default.toml --set resolution=32 --set t_end=2"
  [tg128]="taylor_green --case cases/taylor_green/default.toml --set resolution=128 --set t_end=0.1"
  [imex]="taylor_green --case cases/taylor_green/default.toml --set resolution=316 --set re=1 --set integrator.method=imex --set integrator.fixed_dt=1e-4 --set t_end=4e-4"
  [cav64]="cavity --case cases/cavity/default.toml"
  [cyl20]="cylinder --case cases/cylinder/default.toml"
)
runs=("$@")
[[ ${#runs[@]} -gt 0 ]] || runs=(rhs tg32 tg128 imex cav64 cyl20)
cd "$here"
for r in "${runs[@]}"; do
  if [[ "$r" == rhs ]]; then
    for t in 1 2; do
      echo "rhs: OMP_NUM_THREADS=$t bench_rhs 100000 $t"
      OMP_NUM_THREADS=$t "$bin/bench_rhs" 100000 "$t" | tail -n +1
    done
    continue
  fi
  [[ -n "${cmd[$r]:-}" ]] || { echo "unknown run $r"; exit 2; }
  read -r -a c <<<"${cmd[$r]}"
  for rep in 1 2; do
    for t in 1 2; do
      /usr/bin/time -f "$r $t %e %U+%S" -o "$out/$r.time" env OMP_NUM_THREADS=$t \
        "$bin/${c[0]}" "${c[@]:1}" --out "$out/$r-$t" --force >"$out/$r-$t.log" 2>&1 ||
        { echo "$r on $t threads failed: $out/$r-$t.log"; exit 1; }
      read -r name th wall cpu <"$out/$r.time"
      printf '%-6s %s %8.2f %8.2f\n' "$name" "$th" "$wall" "$(awk -v e="$cpu" 'BEGIN { split(e, a, "+"); print a[1] + a[2] }')"
    done
  done
done
