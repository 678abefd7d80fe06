#!/usr/bin/env bash
# flow_geometry.sh BIN SRC: malformed bodies of the flow driver (docs/flow.md). Each must stop
# before any work (no "particles" line) with exit code 2 and a message naming what is wrong;
# none may crash.
set -u
bin=$1 src=$2
flow=("$bin/bin/flow" --case "$src/cases/flow/square_body_ci.toml")
fails=0
check() {  # check REGEX --set ... : runs flow with the overrides, wants exit 2 and REGEX
  local want=$1
  shift
  local out rc
  out=$("${flow[@]}" "$@" 2>&1)
  rc=$?
  if [ "$rc" -ne 2 ] || ! grep -Eq -- "$want" <<<"$out" || grep -q "particles," <<<"$out"; then
    echo "FAIL ($rc): $* -> $out"
    fails=$((fails + 1))
  else
    echo "ok: $* -> $(tail -1 <<<"$out")"
  fi
}
check "a polygon needs at least 3 points, got 2" --set "body.points=1.3 0.8, 1.7 0.8"
check "a polygon needs at least 3 points, got 0" --set "body.points="
check "intersects itself \(edge 1 crosses edge 3\)" --set "body.points=1.3 0.8, 1.7 1.2, 1.7 0.8, 1.3 1.2"
check "is not inside the box by a spacing" --set "body.points=1.3 0.8, 7 0.8, 7 1.2, 1.3 1.2"
check "is not inside the box by a spacing" --set "body.points=1.3 -0.1, 1.7 -0.1, 1.7 0.4, 1.3 0.4"
check "under 4 cells of the spacing" --set "body.points=1.3 0.8, 1.31 0.8, 1.31 0.81"
check "is not a pair 'x y'" --set "body.points=1.3 0.8; 1.7 0.8, 1.7 1.2"
check "is not a pair 'x y'" --set "body.points=1.3 0.8 0.1, 1.7 0.8, 1.7 1.2"
check "points 1 and 2 coincide" --set "body.points=1.3 0.8, 1.3 0.8, 1.7 1.2"
check "body.radius must be positive" --set body.shape=circle --set body.radius=0
check "\(circle\): the point .* is not inside the box" --set body.shape=circle --set body.radius=2
check "body.shape.*not one of the allowed choices" --set body.shape=triangle
[ "$fails" -eq 0 ] && echo "flow_geometry.sh: ok" || { echo "flow_geometry.sh: $fails failed"; exit 1; }
