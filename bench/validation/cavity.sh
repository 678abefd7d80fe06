#!/usr/bin/env bash
# Cavity validation against Ghia, Ghia & Shin (1982): every number in docs/cases/cavity.md.
#   bench/validation/cavity.sh [RUN...]      runs: re<Re>-<resolution>[-regularized][-m<lid Mach>]
#                                                 [-t<end time, if not steady before>]
#                                                 [-s<steady-state tolerance, default 1e-4>]
#                                                 [-l<scheme.low_mach>]
#                                            (default: re100-32 re100-32-m0.05 re100-64
#                                            re400-64-s0.0002 re1000-64-t66 re100-32-regularized
#                                            re100-128)
# A 128^2 run starts from the 64^2 run's steady state when that output exists (grid sequencing,
# key initial_from): the steady state is the same, the transient is skipped.
# Needs ./mlsale build first. Each run writes out/validation/cavity-<run>/cavity.h5 and its
# summary line to bench/validation/results/cavity-<run>.json (cpu_seconds, steady_time,
# ghia_max_deviation, vortex_center, ...); then tools/plot_cavity.py draws the profiles.
# One thread per run (OMP_NUM_THREADS, default 1) so CPU times compare; about 2 core-hours in all
# on this project's machine (the 128^2 run is most of it).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" OMP_WAIT_POLICY=PASSIVE
runs=("$@")
[[ ${#runs[@]} -gt 0 ]] || runs=(re100-32 re100-32-m0.05 re100-64 re400-64-s0.0002 re1000-64-t66
                                    re1000-64-s0.0002-lthornber_pairs re100-32-regularized
                                    re100-128)
mkdir -p bench/validation/results out/validation
for run in "${runs[@]}"; do
  IFS=- read -r re n opts <<<"$run"
  args=(--case cases/cavity/default.toml --set "re=${re#re}" --set "resolution=$n"
        --set output.interval=10 --out "out/validation/cavity-$run" --force --summary-json)
  for o in ${opts//-/ }; do
    case "$o" in
      regularized | uniform) args+=(--set "lid=$o") ;;
      m*) args+=(--set "mach=${o#m}") ;;
      t*) args+=(--set "t_end=${o#t}") ;;
      s*) args+=(--set "steady.tolerance=${o#s}") ;;
      l*) args+=(--set "scheme.low_mach=${o#l}") ;;
      *) echo "unknown run option '$o' in '$run'" >&2; exit 2 ;;
    esac
  done
  coarse="out/validation/cavity-$re-$((n / 2))/cavity.h5"
  [[ $n -lt 128 || ! -f "$coarse" ]] || args+=(--set "initial_from=$coarse")
  echo "== cavity $run: build/bin/cavity ${args[*]}"
  build/bin/cavity "${args[@]}" >"bench/validation/results/cavity-$run.json" \
    2>"out/validation/cavity-$run.log" || echo "   exit code $? (log: out/validation/cavity-$run.log)"
  grep -E "steady state|ghia_max_deviation|primary vortex" "out/validation/cavity-$run.log" || true
done
/usr/bin/python3 tools/plot_cavity.py bench/validation/results out/validation docs/img
