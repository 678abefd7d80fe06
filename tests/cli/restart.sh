#!/usr/bin/env bash
# restart.sh BIN SRC WORK: an uninterrupted run against runs restarted from its snapshots.
#   fixed steps:    restart from snapshot 2 (and from that restart's snapshot 1) is bit-identical
#   IMEX fixed steps: the same, bit for bit
#   adaptive steps: restart from snapshot 2 agrees to within the integrator tolerance
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
sod="$bin/bin/sod"
tool="$bin/tests/snapshot_tool"
common=(--set t_end=0.1 --set output.interval=0.025 --set output.progress_seconds=0)
echo "== fixed steps"
"$sod" --case "$src/cases/sod/ci.toml" "${common[@]}" --set integrator.fixed_dt=1e-3 \
  --out "$work/fixed" >/dev/null
"$sod" --restart "$work/fixed/sod.h5:2" --out "$work/fixed_r" | grep -E "^restart from"
"$tool" compare "$work/fixed/sod.h5" "$work/fixed_r/sod.h5" 0
echo "== restart of a restart"
"$sod" --restart "$work/fixed_r/sod.h5:1" --out "$work/fixed_rr" | grep -E "^restart from"
"$tool" compare "$work/fixed/sod.h5" "$work/fixed_rr/sod.h5" 0
echo "== fixed steps, moving (Lagrangian) cloud"
"$sod" --case "$src/cases/sod/ci.toml" "${common[@]}" --set integrator.fixed_dt=1e-3 \
  --set scheme.transport=lagrangian --out "$work/lagrangian" >/dev/null
"$sod" --restart "$work/lagrangian/sod.h5:2" --out "$work/lagrangian_r" | grep -E "^restart from"
"$tool" compare "$work/lagrangian/sod.h5" "$work/lagrangian_r/sod.h5" 0 conserved position_state \
  position volume density
echo "== fixed steps, Lagrangian cloud with scheme.smoothing_length = volume (h from V, ratio stored)"
"$sod" --case "$src/cases/sod/ci.toml" "${common[@]}" --set integrator.fixed_dt=1e-3 \
  --set scheme.transport=lagrangian --set scheme.smoothing_length=volume --set strip_width=12 \
  --out "$work/volume_h" >/dev/null
"$sod" --restart "$work/volume_h/sod.h5:2" --out "$work/volume_h_r" | grep -E "^restart from"
"$tool" compare "$work/volume_h/sod.h5" "$work/volume_h_r/sod.h5" 0 conserved position_state \
  position volume density smoothing_length
"$sod" --restart "$work/volume_h_r/sod.h5:1" --out "$work/volume_h_rr" | grep -E "^restart from"
"$tool" compare "$work/volume_h/sod.h5" "$work/volume_h_rr/sod.h5" 0 conserved position_state \
  position volume density smoothing_length
echo "== fixed steps, another preset (the file stores the resolved scheme, not the defaults)"
"$sod" --case "$src/cases/sod/ci.toml" "${common[@]}" --set integrator.fixed_dt=1e-3 \
  --scheme sph-ale --out "$work/sph_ale" >/dev/null
"$sod" --restart "$work/sph_ale/sod.h5:2" --out "$work/sph_ale_r" | grep -E "^restart from"
"$tool" compare "$work/sph_ale/sod.h5" "$work/sph_ale_r/sod.h5" 0 conserved position_state \
  position volume density
echo "== fixed steps, Lagrangian vortex crossing the periodic boundary (unwrapped positions)"
vortex="$bin/bin/isentropic_vortex"
"$vortex" --case "$src/cases/isentropic_vortex/ci.toml" --set t_end=2 --set output.interval=0.5 \
  --set output.progress_seconds=0 --set integrator.fixed_dt=0.02 --set scheme.transport=lagrangian \
  --out "$work/vortex" >/dev/null
"$vortex" --restart "$work/vortex/isentropic_vortex.h5:2" --out "$work/vortex_r" |
  grep -E "^restart from"
"$tool" compare "$work/vortex/isentropic_vortex.h5" "$work/vortex_r/isentropic_vortex.h5" 0 \
  conserved position_state position volume density
echo "== fixed steps, jittered viscous cloud (MLS degree 2 chosen from the cloud, h with it)"
tg="$bin/bin/taylor_green"
"$tg" --case "$src/cases/taylor_green/ci.toml" --set jitter=0.25 --set t_end=0.04 \
  --set output.interval=0.01 --set output.progress_seconds=0 --set integrator.fixed_dt=1e-3 \
  --out "$work/tg" | grep -E "MLS degree 2 \(scheme.irregular_degree\)"
"$tg" --restart "$work/tg/taylor_green.h5:2" --out "$work/tg_r" | grep -E "^restart from"
"$tool" compare "$work/tg/taylor_green.h5" "$work/tg_r/taylor_green.h5" 0
echo "== fixed steps, IMEX with GMRES (ARKODE reset at every output time, so no Newton or"
echo "   preconditioner history crosses a restart point; before: 2.2e-10 apart)"
"$tg" --case "$src/cases/taylor_green/ci.toml" --set t_end=0.04 --set output.interval=0.01 \
  --set output.progress_seconds=0 --set integrator.fixed_dt=1e-3 --set integrator.method=imex \
  --set integrator.linear_solver=gmres --out "$work/tg_imex" >/dev/null
"$tg" --restart "$work/tg_imex/taylor_green.h5:2" --out "$work/tg_imex_r" | grep -E "^restart from"
"$tool" compare "$work/tg_imex/taylor_green.h5" "$work/tg_imex_r/taylor_green.h5" 0
echo "== fixed steps, 3D: the Beltrami flow on a jittered 8^3 cloud (MLS degree 2 chosen from the cloud)"
bel="$bin/bin/beltrami"
"$bel" --case "$src/cases/beltrami/ci.toml" --set jitter=0.25 --set t_end=0.02 \
  --set output.interval=0.005 --set output.progress_seconds=0 --set integrator.fixed_dt=1e-3 \
  --out "$work/beltrami" | grep -E "MLS degree 2 \(scheme.irregular_degree\)"
"$bel" --restart "$work/beltrami/beltrami.h5:2" --out "$work/beltrami_r" | grep -E "^restart from"
"$tool" compare "$work/beltrami/beltrami.h5" "$work/beltrami_r/beltrami.h5" 0
echo "== adaptive steps (rtol 1e-6; measured differences about 1.5e-5 of the maximum, at the shock)"
"$sod" --case "$src/cases/sod/ci.toml" "${common[@]}" --out "$work/adaptive" >/dev/null
"$sod" --restart "$work/adaptive/sod.h5:2" --out "$work/adaptive_r" | grep -E "^restart from"
"$tool" compare "$work/adaptive/sod.h5" "$work/adaptive_r/sod.h5" 1e-4
echo "== the restart keeps the file's parameters and refuses to change the cloud"
set +e
"$sod" --restart "$work/fixed/sod.h5" --set resolution=50 --out "$work/bad" 2>&1 | tee "$work/bad.log"
rc=${PIPESTATUS[0]}
set -e
[ "$rc" -eq 2 ] && grep -q "resolution" "$work/bad.log"
echo "restart.sh: ok"
