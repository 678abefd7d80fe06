#!/usr/bin/env bash
# bench/steady/steady.sh [RUN...]: the steady solves of docs/steady.md, one thread each, run back
# to back; prints one line per run (iterations, GMRES per Newton step, factorisations, CPU s,
# the case's accuracy measure) and draws docs/img/steady_history.png from the runs it made.
#   runs: cav16 cav64 cav128 cav256 cav316 cav400 cav400thornber cav1000-64 cav1000-128 cyl10
#         cyl20-40 cyl20-30 cyl40-30 couette poiseuille  (default: all but cav256 and cav316,
#         which take about 9 and 22 minutes and 7 and 11 GB)
# Outputs go to out/steady/<run>/. Timings are CPU seconds (user) from /usr/bin/time.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${MLSALE_BUILD_DIR:-$here/build}/bin"
out="$here/out/steady"
mkdir -p "$out"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
T0=71.428571428571431  # the channels' fluid temperature at Mach 0.1: isothermal walls at T0
declare -A cmd=(
  [cav16]="cavity --case cases/cavity/steady.toml --set resolution=16"
  [cav64]="cavity --case cases/cavity/steady.toml"
  [cav128]="cavity --case cases/cavity/steady.toml --set resolution=128"
  [cav256]="cavity --case cases/cavity/steady.toml --set resolution=256"
  [cav316]="cavity --case cases/cavity/steady.toml --set resolution=316"
  [cav400]="cavity --case cases/cavity/steady.toml --set re=400 --set scheme.low_mach=thornber_pairs"
  [cav400thornber]="cavity --case cases/cavity/steady.toml --set re=400"
  [cav1000-64]="cavity --case cases/cavity/steady.toml --set re=1000 --set scheme.low_mach=thornber_pairs"
  [cav1000-128]="cavity --case cases/cavity/steady.toml --set re=1000 --set resolution=128 --set scheme.low_mach=thornber_pairs"
  [cyl10]="cylinder --case cases/cylinder/ci.toml --set integrator.method=steady"
  [cyl20-40]="cylinder --case cases/cylinder/default.toml --set re=40 --set integrator.method=steady"
  [cyl20-30]="cylinder --case cases/cylinder/default.toml --set resolution=30 --set far_field_radius=40 --set integrator.method=steady"
  [cyl40-30]="cylinder --case cases/cylinder/default.toml --set re=40 --set resolution=30 --set far_field_radius=40 --set integrator.method=steady"
  [couette]="couette --case cases/couette/default.toml --set integrator.method=steady --set re=0.0125 --set t_diffusion=10 --set wall_temperature=$T0"
  [poiseuille]="poiseuille --case cases/poiseuille/default.toml --set integrator.method=steady --set re=0.0125 --set t_diffusion=10 --set wall_temperature=$T0"
)
runs=("$@")
[[ ${#runs[@]} -gt 0 ]] || runs=(cav16 cav64 cav128 cav400 cav400thornber cav1000-64 cav1000-128 cyl10
  cyl20-40 cyl20-30 cyl40-30 couette poiseuille)
plots=()
cd "$here"
for r in "${runs[@]}"; do
  [[ -n "${cmd[$r]:-}" ]] || { echo "unknown run $r"; exit 2; }
  read -r -a c <<<"${cmd[$r]}"
  mkdir -p "$out/$r"
  /usr/bin/time -f "%U" -o "$out/$r/cpu" "$bin/${c[0]}" "${c[@]:1}" --out "$out/$r" --force \
    >"$out/$r/run.log" 2>&1 || true
  line=$(grep -E "^steady state" "$out/$r/run.log" | head -1)
  acc=$(grep -E "^ghia_max_deviation|^cd |^relative L2 velocity error" "$out/$r/run.log" | head -1)
  printf '%-15s %6s CPU s  %s | %s\n' "$r" "$(cat "$out/$r/cpu")" "$line" "$acc"
  plots+=("$r=$out/$r/${c[0]}.h5")
done
/usr/bin/python3 "$here/tools/plot_steady.py" -o "$out/steady_history.png" "${plots[@]}"
