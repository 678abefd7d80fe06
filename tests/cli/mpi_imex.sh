#!/usr/bin/env bash
# mpi_imex.sh BIN SRC WORK MPIRUN MODE RTOL GROWTH CASE_ARGS...: an IMEX driver run (ARKStep,
# GMRES, diffusion preconditioner) on 2 and 4 MPI ranks (oversubscribed) against the serial
# run. (-np 1 takes the serial path, mpi_sameness.sh checks it: not repeated here.) The
# ranks' preconditioner (Schwarz: each rank's factor of its local matrix; block-Jacobi: of its
# owned block) differs with the rank count, so results are not bitwise (docs/scaling.md).
#   MODE fixed:    the same steps, and the final snapshot within RTOL of the serial one
#                  (snapshot_tool compare: max |a - b| <= RTOL max |a|, field by field)
#   MODE adaptive: the relative L2 velocity error against the exact solution (velocity_rel_l2)
#                  within RTOL (relative) of the serial one; every run passes the case's own
#                  check (check.velocity_rel, exit status 0)
# Both: GMRES iterations per Newton iteration at 4 ranks at most GROWTH times the serial run's;
# the table of iterations is printed. The first argument of CASE_ARGS is the driver.
set -euo pipefail
bin=$1 src=$2 work=$3 mpirun=$4 mode=$5 rtol=$6 growth=$7
shift 7
driver=$1
shift
rm -rf "$work" && mkdir -p "$work"
# mpirun refuses root without these (containers, CI runners).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
field() { python3 -c 'import json,sys; s=json.loads(sys.stdin.readlines()[-1]); st=s["statistics"]
print(s["t_end"], st["steps"], st["newton_iters"], st["linear_iters"], s.get("velocity_rel_l2", "none"))'; }
"$bin/bin/$driver" "$@" --out "$work/serial" --summary-json >"$work/serial.json" \
  2>"$work/serial.log"
read -r t_end steps newton linear verr <<<"$(field <"$work/serial.json")"
declare -A per_newton
per_newton[1]=$(python3 -c "print($linear / $newton)")
echo "serial: t_end $t_end, $steps steps, $newton Newton, $linear GMRES iterations (${per_newton[1]} per Newton), velocity_rel_l2 $verr"
for np in 2 4; do
  "$mpirun" --oversubscribe -np $np "$bin/bin/$driver" "$@" --out "$work/np$np" --summary-json \
    >"$work/np$np.json" 2>"$work/np$np.log"
  grep -q "^MPI: $np ranks" "$work/np$np.log"
  read -r t s n l v <<<"$(field <"$work/np$np.json")"
  per_newton[$np]=$(python3 -c "print($l / $n)")
  echo "np $np: t_end $t, $s steps, $n Newton, $l GMRES iterations (${per_newton[$np]} per Newton), velocity_rel_l2 $v"
  if [ "$t" != "$t_end" ]; then
    echo "mpi_imex.sh: $np ranks ended at t = $t, serial $t_end" >&2
    exit 1
  fi
  if [ "$mode" = fixed ]; then
    if [ "$s" != "$steps" ]; then
      echo "mpi_imex.sh: $np ranks took $s steps, serial $steps" >&2
      exit 1
    fi
    "$bin/tests/snapshot_tool" compare "$work/serial/$driver.h5" "$work/np$np/$driver.h5" "$rtol"
  else
    python3 -c "
import sys
a, b = $verr, $v
d = abs(a - b) / abs(a)
print('velocity_rel_l2 %.12e vs serial %.12e: relative difference %.2e' % (b, a, d))
sys.exit(0 if d <= $rtol else 1)"
  fi
done
python3 -c "
import sys
g = ${per_newton[4]} / ${per_newton[1]}
print('GMRES iterations per Newton iteration, 4 ranks / serial: %.3f (at most $growth)' % g)
sys.exit(0 if g <= $growth else 1)"
echo "mpi_imex.sh: ok"
