#!/usr/bin/env bash
# mpi_sameness.sh BIN SRC WORK MPIRUN RTOL CASE_ARGS...: a driver run on 1, 2 and 4 MPI ranks
# (oversubscribed: the machine may have fewer cores) gives the serial run's final snapshot, every
# field within RTOL (0: bit for bit), and the same number of steps and right-hand sides (the
# summary's "statistics"). The first argument of CASE_ARGS is the driver.
set -euo pipefail
bin=$1 src=$2 work=$3 mpirun=$4 rtol=$5
shift 5
driver=$1
shift
rm -rf "$work" && mkdir -p "$work"
# mpirun refuses root without these (containers, CI runners).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
stats() { python3 -c 'import json,sys; s=json.loads(sys.stdin.readlines()[-1]); st=s["statistics"]; print(s["t_end"], st["steps"], st["rhs_explicit_evals"])'; }
"$bin/bin/$driver" "$@" --out "$work/serial" --summary-json >"$work/serial.json" 2>"$work/serial.log"
want=$(stats <"$work/serial.json")
for np in 1 2 4; do
  "$mpirun" --oversubscribe -np $np "$bin/bin/$driver" "$@" --out "$work/np$np" --summary-json \
    >"$work/np$np.json" 2>"$work/np$np.log"
  got=$(stats <"$work/np$np.json")
  if [ "$got" != "$want" ]; then
    echo "mpi_sameness.sh: $np ranks: t_end steps rhs = $got, serial $want" >&2
    exit 1
  fi
  "$bin/tests/snapshot_tool" compare "$work/serial/$driver.h5" "$work/np$np/$driver.h5" "$rtol"
  [ "$np" = 1 ] || grep -q "^MPI: $np ranks" "$work/np$np.log"
done
echo "mpi_sameness.sh: ok ($want)"
