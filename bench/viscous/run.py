#!/usr/bin/env python3
"""Work-precision of the viscous settings of the sixth session of 15 Dec 2026 (issue 4).

1. ns_manufactured on the 0.25-jittered cloud (cases/ns_manufactured/ci.toml, explicit, t = 0.2)
   at 24, 32, 48, 64 for three schemes: MLS degree 1; degree 1 with degree-2 viscous gradients
   (scheme.viscous_degree = 2); degree 2 (h/dx = 1.6). CPU seconds against the L2 errors.
2. Taylor-Green on an ALE cloud, 32^2, Re 1, to two e-folds (t = 0.0254): explicit against IMEX
   (GMRES, the diffusion preconditioner, J v in the conserved unknowns).

Usage (repository root, after `./mlsale build`):
  /usr/bin/python3 bench/viscous/run.py      # about 3 CPU minutes on this project's machine
Writes bench/viscous/results/viscous.csv and prints the tables of docs/viscous.md. One thread
per run.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "work_precision"))
import common  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
NS_CASE = os.path.join(common.ROOT, "cases", "ns_manufactured", "ci.toml")
SCHEMES = (("degree 1", {}),
           ("degree 1, viscous_degree 2", {"scheme.viscous_degree": 2}),
           ("degree 2", {"scheme.degree": 2}))
RESOLUTIONS = (24, 32, 48, 64)
COLUMNS = ["study", "variant", "resolution", "cpu_seconds", "steps", "density_l2", "velocity_l2",
           "pressure_l2", "velocity_rel_l2", "rc", "command"]


def l2(summary, var):
    return (summary or {}).get("errors", {}).get(var, {}).get("l2")


def row(study, variant, resolution, case, sets, extra=()):
    summary, rc, cpu, _, err = common.run(case, sets, extra)
    s = summary or {}
    r = {"study": study, "variant": variant, "resolution": resolution, "cpu_seconds": round(cpu, 3),
         "steps": s.get("statistics", {}).get("steps"), "density_l2": l2(s, "density"),
         "velocity_l2": l2(s, "velocity"), "pressure_l2": l2(s, "pressure"),
         "velocity_rel_l2": s.get("velocity_rel_l2"), "rc": rc,
         "command": common.shell_line(case, sets, extra)}
    print("%-16s %-28s %4s CPU %7.2f s velocity L2 %s rc %s" % (
        study, variant, resolution, cpu, common.fmt(r["velocity_l2"]), rc), flush=True)
    if rc != 0:
        print("  " + common.last_error_line(err))
    return r


def main():
    common.need_build(["ns_manufactured", "taylor_green"])
    rows = []
    for name, sets in SCHEMES:
        for n in RESOLUTIONS:
            st = dict(sets, **{"jitter": 0.25, "resolution": n, "integrator.method": "explicit"})
            rows.append(row("ns_manufactured", name, n, "ns_manufactured", st,
                            ("--case", NS_CASE)))
    for method in ("explicit", "imex"):
        st = {"resolution": 32, "re": 1, "t_end": 0.0254, "scheme.transport": "ale",
              "integrator.method": method}
        rows.append(row("taylor_green_ale", method, 32, "taylor_green", st))
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    common.write_csv(os.path.join(HERE, "results", "viscous.csv"), rows, COLUMNS)

    print("\n| scheme | N | density | velocity | pressure | CPU s |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        if r["study"] == "ns_manufactured":
            print("| %s | %d | %s | %s | %s | %.2f |" % (
                r["variant"], r["resolution"], common.fmt(r["density_l2"], ".3e"),
                common.fmt(r["velocity_l2"], ".3e"), common.fmt(r["pressure_l2"], ".3e"),
                r["cpu_seconds"]))
    print("\n| Taylor-Green ALE 32^2, Re 1 | steps | CPU s | relative L2 velocity |")
    print("| --- | --- | --- | --- |")
    for r in rows:
        if r["study"] == "taylor_green_ale":
            print("| %s | %s | %.2f | %s |" % (r["variant"], r["steps"], r["cpu_seconds"],
                                             common.fmt(r["velocity_rel_l2"], ".4e")))


if __name__ == "__main__":
    main()
