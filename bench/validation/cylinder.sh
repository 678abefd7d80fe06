#!/usr/bin/env bash
# Cylinder validation runs behind docs/cases/cylinder.md.
#   bench/validation/cylinder.sh [RUN...]   runs: re<Re>-<resolution>[-ff<far-field radius in D>]
#                                                 [-m<free-stream Mach>]
#                                           (default: re20-20 re40-20 re20-20-ff40 re100-20
#                                            re20-30-ff40 re40-30-ff40 re100-30-ff40)
# Needs ./mlsale build first. Steady runs (Re <= 40) stop at the steady-state criterion; Re 100
# runs to t = 150 with a small initial perturbation to start the shedding. Each run writes
# out/validation/cylinder-<run>/cylinder.h5 and its summary line to
# bench/validation/results/cylinder-<run>.json (cd, cd_pressure, cd_viscous, recirculation_length,
# separation_angle_deg, strouhal, cd_mean, cl_amplitude, cpu_seconds), then the plots.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" OMP_WAIT_POLICY=PASSIVE
runs=("$@")
[[ ${#runs[@]} -gt 0 ]] || runs=(re20-20 re40-20 re20-20-ff40 re100-20 re20-30-ff40 re40-30-ff40
                                  re100-30-ff40)
mkdir -p bench/validation/results out/validation docs/img
for run in "${runs[@]}"; do
  IFS=- read -r re n opts <<<"$run"
  re=${re#re}
  ff="" mach=""
  for o in ${opts//-/ }; do
    case "$o" in
      ff*) ff=$o ;;
      m*) mach=${o#m} ;;
      *) echo "unknown run option '$o' in '$run'" >&2; exit 2 ;;
    esac
  done
  args=(--case cases/cylinder/default.toml --set "re=$re" --set "resolution=$n"
        --set forces.interval=0.25 --out "out/validation/cylinder-$run" --force --summary-json
        --set integrator.method=explicit)  # the marched rows; bench/steady/ has the steady solves
  [[ -z "$ff" ]] || args+=(--set "far_field_radius=${ff#ff}")
  [[ -z "$mach" ]] || args+=(--set "mach=$mach")
  if (( ${re%.*} > 50 )); then
    args+=(--set t_end=150 --set steady.tolerance=0 --set perturbation=0.1 --set forces.interval=0.1)
  fi
  echo "== cylinder $run: build/bin/cylinder ${args[*]}"
  build/bin/cylinder "${args[@]}" >"bench/validation/results/cylinder-$run.json" \
    2>"out/validation/cylinder-$run.log" || echo "   exit code $? (log: out/validation/cylinder-$run.log)"
  grep -E "^cd |recirculation|second half" "out/validation/cylinder-$run.log" || true
  /usr/bin/python3 tools/plot_cylinder.py "out/validation/cylinder-$run/cylinder.h5" \
    -o "docs/img/cylinder_$run" || true
done
