#!/usr/bin/env bash
# channel_reference.sh BIN SRC WORK DRIVER TOL [--set ...]: runs a channel driver (couette or
# poiseuille) and checks its velocity against the compressible 1D reference of the same model
# (bench/couette_compressible/reference.py): the solution of the equations mlsale solves, which,
# unlike the incompressible series, carries the wall-normal velocity of the viscous heating.
set -euo pipefail
bin=$1 src=$2 work=$3 driver=$4 tol=$5
shift 5
rm -rf "$work" && mkdir -p "$work"
"$bin/bin/$driver" "$@" --set output.progress_seconds=0 --out "$work/run" | tail -3
/usr/bin/python3 "$src/bench/couette_compressible/reference.py" --compare "$work/run/$driver.h5" \
  --cells 1600 --check "$tol"
