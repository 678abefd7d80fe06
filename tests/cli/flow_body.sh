#!/usr/bin/env bash
# flow_body.sh BIN SRC WORK: flow past the square body of cases/flow/square_body_ci.toml, solved
# for its steady state. The case is symmetric about y = 1 (cloud, body, conditions), so the
# steady flow must be: u even and v odd in y - 1, to the solver's tolerance. Behind the body, at
# Re 20, the flow separates: u < 0 on the centreline just downstream (a recirculation bubble).
# Its lift is zero by the same symmetry, and the series `forces` ends at the summary's cd. The
# line probe along the axis behind the body sees the reversed flow too.
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$bin/bin/flow" --case "$src/cases/flow/square_body_ci.toml" --out "$work" --check \
  --set "probes.line=1.7 1, 3 1" --set "probes.points=1 1.5, 3 1" >"$work/run.log"
grep -E "^steady state: converged" "$work/run.log"
/usr/bin/python3 - "$work/flow.h5" <<'PY'
import sys
import h5py
import numpy as np

f = h5py.File(sys.argv[1], "r")
snaps = sorted(k for k in f["snapshots"] if f["snapshots"][k].attrs.get("complete", 0) == 1)
s = f["snapshots"][snaps[-1]]
x, u = s["position"][...], s["velocity"][...]
key = {(round(a, 9), round(b, 9)): i for i, (a, b) in enumerate(x)}
mirror = np.array([key[(round(a, 9), round(2.0 - b, 9))] for a, b in x])
even = np.abs(u[:, 0] - u[mirror, 0]).max() / np.abs(u[:, 0]).max()
odd = np.abs(u[:, 1] + u[mirror, 1]).max() / np.abs(u[:, 1]).max()
line = (np.abs(x[:, 1] - 1.0) < 0.05) & (x[:, 0] > 1.7) & (x[:, 0] < 2.1)
umin = u[line, 0].min()
print(f"symmetry: u {even:.2e}, v {odd:.2e} of their largest values; "
      f"u on the centreline behind the body down to {umin:.4f}")
assert even < 1e-6 and odd < 1e-6, "the steady flow is not symmetric about y = 1"
assert umin < 0, "no recirculation behind the body"
cd, cl = float(f["summary"].attrs["cd"]), float(f["summary"].attrs["cl"])
t, cds = f["series"]["forces"][...][:, 0], f["series"]["forces"][...][:, 1]
line = f["series"]["line"][...]
probes = f["series"]["probes"][...]
print(f"line probe behind the body: u down to {line[:, 3].min():.4f}; probes {probes.shape}")
assert line.shape == (101, 7) and probes.shape[1] == 7
assert line[:, 3].min() < 0, "the line probe misses the recirculation"
assert abs(line[0, 1] - 1.7) < 1e-12 and abs(line[-1, 1] - 3) < 1e-12
print(f"cd {cd:.4f}, cl {cl:.2e}; {len(t)} samples in the series forces")
assert abs(cl) < 1e-6 * cd, "a symmetric flow has no lift"
assert abs(cds[-1] - cd) < 1e-12 * cd and len(t) >= 2, "the forces series ends at the final cd"
PY
echo "flow_body.sh: ok"
