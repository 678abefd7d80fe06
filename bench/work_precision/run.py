#!/usr/bin/env python3
"""Work-precision sweep: error against CPU time for Taylor-Green (Re = 1, 10, 100), the
manufactured Navier-Stokes solution (Re = 1) and Couette start-up (Re = 1, 0.01), explicit
against IMEX, over resolution, MLS degree, reconstruction,
preset, ARK order and tolerance (a chosen subset, not the Cartesian product: docs/benchmarks.md).

    /usr/bin/python3 bench/work_precision/run.py            # full sweep (about 38 CPU minutes)
    /usr/bin/python3 bench/work_precision/run.py --quick    # under 10 minutes (about 80 CPU seconds)

Needs the drivers built (`./mlsale build`); builds nothing. Runs one driver at a time with
OMP_NUM_THREADS=1 and measures each run's CPU time with getrusage(RUSAGE_CHILDREN).
Writes bench/work_precision/results/{full,quick}.csv and a markdown file of the tables, and
the plots: docs/img/wp_<case>.png (full) or results/quick_<case>.png (quick). Prints, per case,
the IMEX/explicit CPU comparison.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

EXPLICIT = {"integrator.method": "explicit"}
# KLU on the exact two-ring Jacobian, ARKODE's default setup policy.
IMEX_DIRECT = {"integrator.method": "imex", "integrator.linear_solver": "direct"}
# GMRES preconditioned by KLU factors of I - gamma J (the exact Jacobian) with rare
# refactorisations: one factorisation per run unless Newton fails.
IMEX_GMRES = {"integrator.method": "imex", "integrator.linear_solver": "gmres",
              "integrator.preconditioner": "jacobian",
              "integrator.lsetup_frequency": 1000, "integrator.delta_gamma_max": 100,
              "integrator.max_steps_between_jac": 1000}
# GMRES preconditioned by the scalar one-ring diffusion matrix (docs/viscous.md), default
# setup policy; no Jacobian is assembled. This is what linear_solver = auto picks on 2D clouds.
IMEX_DIFFUSION = {"integrator.method": "imex", "integrator.linear_solver": "gmres",
                  "integrator.preconditioner": "diffusion"}

SCHEMES = [  # (label, settings) on top of the default mls-sph-ale, degree 1, linear
    ("degree 2, linear", {"scheme.degree": 2}),
    ("degree 2, quadratic", {"scheme.degree": 2, "scheme.reconstruction": "quadratic"}),
    ("first order", {"scheme.reconstruction": "first_order"}),
    ("fvpm (eulerian)", {"scheme.preset": "fvpm", "scheme.transport": "eulerian"}),
    ("sph-ale (eulerian)", {"scheme.preset": "sph-ale", "scheme.transport": "eulerian"}),
    ("gizmo-mfv (eulerian)", {"scheme.preset": "gizmo-mfv", "scheme.transport": "eulerian"}),
    ("fpm", {"scheme.preset": "fpm"}),
]
# fvpm, sph-ale and gizmo-mfv are Lagrangian presets; the viscous operator is Eulerian only
# (moving particles with the implicit part are a ConfigError), so they run with transport=eulerian.


def integ(family, order=3, rtol=1e-6, cfl=None):
    base = {"explicit": EXPLICIT, "imex-direct": IMEX_DIRECT, "imex-gmres": IMEX_GMRES,
            "imex-diffusion": IMEX_DIFFUSION}[family]
    s = dict(base)
    s["integrator.order"] = order
    s["integrator.rtol"] = rtol
    s["integrator.atol"] = rtol * 1e-3
    if cfl is not None:
        s["integrator.cfl"] = cfl
    label = "%s o%d rtol %.0e" % (family, order, rtol) + ("" if cfl is None else " cfl %g" % cfl)
    return family, label, s


def plan(quick):
    """List of (case, driver, family, label, group, settings)."""
    runs = []
    tg_t = {1: 0.0127, 10: 0.1, 100: 0.1}  # one velocity e-folding at Re = 1, capped at 0.1
    for re in (1, 10, 100):
        case = "tg_re%d" % re
        base = {"re": re, "t_end": tg_t[re]}
        res_all = (16, 24, 32) if quick else (16, 24, 32, 48, 64)
        # Re = 1 is the stiff case IMEX is for: also 96^2 and 128^2 (explicit 128^2: ~200 s).
        res_fine = res_all if (quick or re != 1) else res_all + (96, 128)

        def add(fam_label_set, res, group="integrator", extra=None):
            fam, label, s = fam_label_set
            for n in res:
                st = dict(base, resolution=n, **s)
                st.update(extra or {})
                runs.append((case, "taylor_green", fam, label, group, st))

        add(integ("explicit", cfl=1.0), res_fine)
        add(integ("imex-diffusion", cfl=1.0), res_fine)
        add(integ("imex-diffusion"), res_fine)  # default cfl 0.5
        add(integ("imex-direct"), (16,) if quick else ((16, 24, 32) if re == 1 else (16, 24)))
        if quick:
            continue
        add(integ("imex-gmres"), (16, 24, 32))
        add(integ("explicit"), res_all)  # default cfl 0.5
        # the same looser tolerance for both families: explicit at cfl 1 is limited by the
        # stability bound, but rtol 1e-4 still saves steps where the error estimate binds
        add(integ("imex-diffusion", rtol=1e-4, cfl=1.0), res_fine)
        add(integ("explicit", rtol=1e-4, cfl=1.0), res_fine)
        # and past the estimated stable step, for both: the viscous estimate of the explicit
        # step is conservative (at 64^2, Re 1, explicit at cfl 1.5-3 still runs, error-limited,
        # in 2/3 of the steps), and IMEX's acoustic cap may be too
        add(integ("imex-diffusion", rtol=1e-4, cfl=2.0), res_fine)
        add(integ("explicit", rtol=1e-4, cfl=2.0), res_fine)
        # the second-order IMEX pair (two implicit stages a step), and both families at rtol 1e-3
        add(integ("imex-diffusion", order=2, rtol=1e-4, cfl=2.0), res_fine)
        add(integ("imex-diffusion", order=2, rtol=1e-3, cfl=2.0), res_fine)
        add(integ("imex-diffusion", rtol=1e-3, cfl=2.0), res_fine)
        add(integ("explicit", rtol=1e-3, cfl=2.0), res_fine)
        for o in (4, 5):
            add(integ("imex-diffusion", order=o, cfl=1.0), (32, 64))
        for o in (2, 4, 5):
            add(integ("explicit", order=o, cfl=1.0), (32,))
        add(integ("explicit", rtol=1e-8, cfl=1.0), (32,))
        add(integ("imex-diffusion", rtol=1e-8, cfl=1.0), (32,))
        for slabel, ss in SCHEMES:
            fam, label, s = integ("explicit", cfl=1.0)
            add((fam, slabel + ", " + label, s), (24, 48), group="scheme", extra=ss)

    # Manufactured Navier-Stokes solution (docs/viscous.md) on its default jittered cloud, at
    # Re = 1 so that viscosity is stiff: walls of no kind, a source, variable density.
    for n_list, fams in ((((16, 24, 32) if quick else (16, 24, 32, 48, 64)),
                          [integ("explicit", cfl=1.0), integ("imex-diffusion", cfl=1.0)]
                          + ([] if quick else [integ("imex-diffusion"), integ("explicit")])),):
        for fam, label, s in fams:
            for n in n_list:
                runs.append(("nsm_re1", "ns_manufactured", fam, label, "integrator",
                             dict({"re": 1, "t_end": 0.2, "resolution": n}, **s)))

    for re, td in ((1, 0.1), (0.01, 0.2)):
        case = "couette_re%g" % re
        base = {"re": re, "t_diffusion": td}
        res = (10, 20, 40) if quick else (10, 20, 40, 80)
        for fls in ([integ("explicit", cfl=1.0), integ("imex-direct")] if quick else
                    [integ("explicit", cfl=1.0), integ("explicit"), integ("imex-direct"),
                     integ("imex-direct", order=4), integ("imex-direct", order=5),
                     integ("imex-gmres"), integ("imex-diffusion"),
                     integ("imex-direct", rtol=1e-4)]):
            fam, label, s = fls
            for n in (res if fam != "explicit" or "cfl" in label else res[:3]):
                runs.append((case, "couette", fam, label, "integrator", dict(base, resolution=n,
                                                                             **s)))
    return runs


COLUMNS = ["case", "driver", "group", "family", "label", "re", "resolution", "degree",
           "reconstruction", "preset", "order", "rtol", "cfl", "linear_solver", "particles",
           "unknowns", "steps", "step_attempts", "rhs_explicit_evals", "rhs_implicit_evals",
           "newton_iters", "newton_conv_fails", "linear_iters", "linear_setups", "jac_evals",
           "jacobian_nnz", "factor_seconds", "cpu_seconds", "wall_seconds", "threads",
           "velocity_rel_l2", "velocity_l1", "velocity_l2", "velocity_linf", "density_l2",
           "pressure_l2", "rc", "message", "command"]


def row_of(case, driver, fam, label, group, st, summary, rc, cpu, wall, err):
    r = {"case": case, "driver": driver, "group": group, "family": fam, "label": label,
         "re": st.get("re"), "resolution": st.get("resolution"), "rc": rc,
         "cpu_seconds": round(cpu, 3), "wall_seconds": round(wall, 3),
         "threads": common.THREADS, "command": common.shell_line(driver, st)}
    if summary:
        P = summary.get("parameters", {})
        sc = summary.get("scheme", "")
        def scheme_field(name):
            for line in sc.splitlines():
                if line.startswith(name + " ="):
                    return line.split("=", 1)[1].strip().strip('"')
            return ""
        r.update({"degree": scheme_field("degree"), "reconstruction":
                  scheme_field("reconstruction"), "preset": scheme_field("preset"),
                  "order": st.get("integrator.order"), "rtol": st.get("integrator.rtol"),
                  "cfl": st.get("integrator.cfl", 0.5),
                  "linear_solver": (st.get("integrator.linear_solver", "auto") +
                                    ("+" + st["integrator.preconditioner"]
                                     if "integrator.preconditioner" in st else ""))
                  if fam != "explicit" else "",
                  "particles": summary.get("particles"), "unknowns": summary.get("unknowns"),
                  "velocity_rel_l2": summary.get("velocity_rel_l2")})
        s = summary.get("statistics", {})
        for k in ("steps", "step_attempts", "rhs_explicit_evals", "rhs_implicit_evals",
                  "newton_iters", "newton_conv_fails", "linear_iters", "linear_setups",
                  "jac_evals", "jacobian_nnz", "factor_seconds"):
            r[k] = s.get(k)
        e = summary.get("errors", {})
        for k in ("l1", "l2", "linf"):
            r["velocity_" + k] = e.get("velocity", {}).get(k)
        r["density_l2"] = e.get("density", {}).get("l2")
        r["pressure_l2"] = e.get("pressure", {}).get("l2")
        del P
    if rc != 0:
        r["message"] = common.last_error_line(err)
    return r


def pareto(points):
    """points: list of (cpu, err, row); the non-dominated ones, by increasing CPU."""
    front, best = [], math.inf
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best * 0.995:  # a real improvement, not a rounding-level one
            front.append(p)
            best = p[1]
    return front


def cheapest_reaching(points, level, slack=1.01):
    c = [p[0] for p in points if p[1] <= level * slack]
    return min(c) if c else None


def ok(r):
    return r["rc"] == 0 and isinstance(r.get("velocity_rel_l2"), float) and \
        math.isfinite(r["velocity_rel_l2"])


def tables(rows):
    """Markdown: per case, the IMEX/explicit comparison per resolution and on the fronts."""
    out = []
    for case in dict.fromkeys(r["case"] for r in rows):
        rs = [r for r in rows if r["case"] == case and ok(r) and r["group"] == "integrator"]
        ex = [(r["cpu_seconds"], r["velocity_rel_l2"], r) for r in rs if r["family"] == "explicit"]
        im = [(r["cpu_seconds"], r["velocity_rel_l2"], r) for r in rs if r["family"] != "explicit"]
        out.append("\n### %s\n" % case)
        out.append("| resolution | best explicit: error, CPU s (config) | best IMEX: error, CPU s "
                   "(config) | explicit CPU / IMEX CPU |")
        out.append("| --- | --- | --- | --- |")
        for n in sorted(set(r["resolution"] for r in rs)):
            e_n = [p for p in ex if p[2]["resolution"] == n]
            i_n = [p for p in im if p[2]["resolution"] == n]
            if not e_n or not i_n:
                continue
            be = min(e_n, key=lambda p: p[0])
            bi = min(i_n, key=lambda p: p[0])
            out.append("| %d | %.3e, %.3g (%s) | %.3e, %.3g (%s) | %.3g |" % (
                n, be[1], be[0], be[2]["label"], bi[1], bi[0], bi[2]["label"], be[0] / bi[0]))
        out.append("\nOn the Pareto fronts (cheapest run of each kind reaching the explicit "
                   "front's error, 1 % slack):\n")
        out.append("| error level | explicit CPU s | IMEX CPU s | explicit / IMEX |")
        out.append("| --- | --- | --- | --- |")
        for cpu, err, r in pareto(ex):
            ci = cheapest_reaching(im, err)
            out.append("| %.3e (%d) | %.3g | %s | %s |" % (
                err, r["resolution"], cpu, common.fmt(ci), "-" if ci is None else
                "%.3g" % (cpu / ci)))
    return "\n".join(out) + "\n"


def plot(rows, case, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rs = [r for r in rows if r["case"] == case and ok(r)]
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    style = {"explicit": ("tab:blue", "o"), "imex-direct": ("tab:red", "s"),
             "imex-gmres": ("tab:orange", "D"), "imex-diffusion": ("tab:purple", "^")}
    for fam, (col, mk) in style.items():
        pts = [r for r in rs if r["family"] == fam and r["group"] == "integrator"]
        if pts:
            ax.scatter([r["cpu_seconds"] for r in pts], [r["velocity_rel_l2"] for r in pts],
                       c=col, marker=mk, s=28, label=fam, zorder=3)
    sch = [r for r in rs if r["group"] == "scheme"]
    markers = "v^<>pPX*h"
    for k, slabel in enumerate(dict.fromkeys(r["label"].split(", explicit")[0] for r in sch)):
        pts = [r for r in sch if r["label"].startswith(slabel + ", explicit")]
        ax.scatter([r["cpu_seconds"] for r in pts], [r["velocity_rel_l2"] for r in pts],
                   c="tab:green", marker=markers[k % len(markers)], s=30, alpha=0.7,
                   label="explicit, " + slabel, zorder=3)
    for r in rs:
        ax.annotate(str(r["resolution"]), (r["cpu_seconds"], r["velocity_rel_l2"]),
                    textcoords="offset points", xytext=(3, 3), fontsize=6, color="0.4")
    front = pareto([(r["cpu_seconds"], r["velocity_rel_l2"], r) for r in rs])
    if front:
        xs, ys = [], []
        for cpu, err, _ in front:
            if xs:
                xs.append(cpu)
                ys.append(ys[-1])
            xs.append(cpu)
            ys.append(err)
        ax.plot(xs, ys, "k--", lw=1, zorder=2, label="Pareto front")
        ax.scatter([p[0] for p in front], [p[1] for p in front], s=90, facecolors="none",
                   edgecolors="k", zorder=4)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU seconds (whole run, 1 thread)")
    ax.set_ylabel("relative L2 velocity error")
    ax.set_title("work-precision: %s (numbers: particles across)" % case)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the <10-minute variant")
    ap.add_argument("--plot-only", action="store_true", help="redraw from the existing CSV")
    a = ap.parse_args()
    mode = "quick" if a.quick else "full"
    csv_path = os.path.join(HERE, "results", mode + ".csv")
    common.need_build(["taylor_green", "couette", "ns_manufactured"])
    if a.plot_only:
        import csv
        with open(csv_path) as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            for k in ("cpu_seconds", "velocity_rel_l2"):
                r[k] = float(r[k]) if r[k] not in ("", None) else None
            r["resolution"] = int(r["resolution"])
            r["rc"] = int(r["rc"]) if r["rc"].lstrip("-").isdigit() else r["rc"]
    else:
        runs = plan(a.quick)
        rows, total = [], 0.0
        for k, (case, driver, fam, label, group, st) in enumerate(runs):
            summary, rc, cpu, wall, err = common.run(driver, st)
            total += cpu
            r = row_of(case, driver, fam, label, group, st, summary, rc, cpu, wall, err)
            rows.append(r)
            print("[%3d/%d] %-12s %-48s N=%-3s err %-10s CPU %7.2f s rc %s" % (
                k + 1, len(runs), case, label, st["resolution"],
                common.fmt(r.get("velocity_rel_l2")), cpu, rc), flush=True)
            if rc != 0:
                print("        " + r.get("message", ""), flush=True)
        common.write_csv(csv_path, rows, COLUMNS)
        print("total CPU %.1f s; wrote %s" % (total, os.path.relpath(csv_path, common.ROOT)))
    md = tables(rows)
    with open(os.path.join(HERE, "results", mode + "_tables.md"), "w") as f:
        f.write(md)
    print(md)
    for case in dict.fromkeys(r["case"] for r in rows):
        path = (os.path.join(common.ROOT, "docs", "img", "wp_%s.png" % case) if mode == "full"
                else os.path.join(HERE, "results", "quick_%s.png" % case))
        plot(rows, case, path)
        print("plot:", os.path.relpath(path, common.ROOT))


if __name__ == "__main__":
    main()
