#!/usr/bin/env bash
# cylinder.sh BIN SRC WORK: the cylinder's CI variant (coarse, short) must report drag split into
# pressure and viscous parts, zero lift for the symmetric start-up flow, the wake measures, and
# write the force history and wall shear as series in its HDF5 output.
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$bin/bin/cylinder" --case "$src/cases/cylinder/ci.toml" --out "$work" --force >"$work/run.log" 2>&1
cat "$work/run.log"
grep -E "^cd [0-9.]+ \(pressure [0-9.]+, viscous [0-9.]+\), cl -?0\.0000$" "$work/run.log"
grep -E "^recirculation length [0-9.]+ D, separation angle [0-9.]+ deg" "$work/run.log"
h5ls "$work/cylinder.h5/series" | grep -E "^forces .*\{9/"      # t = 0, 0.25, ..., 2
h5ls "$work/cylinder.h5/series" | grep -E "^wall_shear "
echo "cylinder.sh: ok"
