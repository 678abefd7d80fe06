#!/usr/bin/env bash
# mpi_restart.sh BIN SRC WORK MPIRUN: restarts across rank counts (issue 21). The file stays one
# file written by rank 0 (the gathered state); a restart reads it on every rank and each rank
# keeps its own part of the new decomposition.
#   explicit, fixed step: a run on 4 ranks, restarted from its snapshot 2 on 2 ranks and on 1
#     (the serial path), ends bit for bit where the uninterrupted 4-rank run ends (which is the
#     serial run bit for bit, mpi_taylor_green_fixed_step); and a 2-rank restart of the 1-rank
#     restart's snapshot 1 as well
#   IMEX, fixed step (GMRES, block-Jacobi): restarted on 4 ranks, bit for bit the uninterrupted
#     4-rank run (ARKODE is reset at every output time, so no Newton or preconditioner history
#     crosses the restart point); restarted on 2 ranks, within 1e-10 of it (the block-Jacobi
#     preconditioner changes with the rank count, so GMRES stops at other iterates)
set -euo pipefail
bin=$1 src=$2 work=$3 mpirun=$4
rm -rf "$work" && mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tg="$bin/bin/taylor_green"
tool="$bin/tests/snapshot_tool"
common=(--case "$src/cases/taylor_green/ci.toml" --set t_end=0.04 --set output.interval=0.01
  --set output.progress_seconds=0 --set integrator.fixed_dt=1e-3)
mpi() { "$mpirun" --oversubscribe -np "$@"; }
echo "== explicit, fixed step: 4 ranks, restarted on 2 and on 1"
mpi 4 "$tg" "${common[@]}" --set integrator.method=explicit --out "$work/np4" >/dev/null
mpi 2 "$tg" --restart "$work/np4/taylor_green.h5:2" --out "$work/np4_r2" | grep -E "^restart from"
"$tool" compare "$work/np4/taylor_green.h5" "$work/np4_r2/taylor_green.h5" 0
mpi 1 "$tg" --restart "$work/np4/taylor_green.h5:2" --out "$work/np4_r1" | grep -E "^restart from"
"$tool" compare "$work/np4/taylor_green.h5" "$work/np4_r1/taylor_green.h5" 0
echo "== restart of the 1-rank restart, on 2 ranks"
mpi 2 "$tg" --restart "$work/np4_r1/taylor_green.h5:1" --out "$work/np4_r1_r2" |
  grep -E "^restart from"
"$tool" compare "$work/np4/taylor_green.h5" "$work/np4_r1_r2/taylor_green.h5" 0
echo "== IMEX, fixed step: 4 ranks, restarted on 4 and on 2"
mpi 4 "$tg" "${common[@]}" --set integrator.method=imex --set integrator.linear_solver=gmres \
  --set integrator.rtol=1e-10 --set integrator.atol=1e-12 --out "$work/imex4" >/dev/null
mpi 4 "$tg" --restart "$work/imex4/taylor_green.h5:2" --out "$work/imex4_r4" |
  grep -E "^restart from"
"$tool" compare "$work/imex4/taylor_green.h5" "$work/imex4_r4/taylor_green.h5" 0
mpi 2 "$tg" --restart "$work/imex4/taylor_green.h5:2" --out "$work/imex4_r2" |
  grep -E "^restart from"
"$tool" compare "$work/imex4/taylor_green.h5" "$work/imex4_r2/taylor_green.h5" 1e-10
echo "mpi_restart.sh: ok"
