#!/usr/bin/env python3
"""Stability stress tests (issue 7): largest stable fixed step against Re (explicit vs IMEX),
particle disorder, long runs, Mach sweep with and without the low-Mach fix, ALE with strong
shifting and Lagrangian clouds until they degrade.

    /usr/bin/python3 bench/stability/run.py            # full suite (about 7 CPU minutes)
    /usr/bin/python3 bench/stability/run.py --quick    # under 10 minutes (about 2 CPU minutes)
    /usr/bin/python3 bench/stability/run.py --only step,mach   # some sections

Needs the drivers built (`./mlsale build`); builds nothing. One driver at a time,
OMP_NUM_THREADS=1, CPU time from getrusage(RUSAGE_CHILDREN). Writes
bench/stability/results/{full,quick}.csv (one row per run) and {full,quick}.md (the tables of
docs/stability.md), and prints the tables. Every run that ends in anything other than success
or a clear error message (exit 4 or 5 with "<driver>: error: ..."), e.g. a crash, a signal,
exit 1, NaN in a "successful" summary, or a timeout, is listed under "BUGS" at the end.
"""
import argparse
import math
import os
import re as regex
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "work_precision"))
import common  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROWS = []
BUGS = []
GAPS = []  # clear message, but with --out no last good state was written
TMP = tempfile.mkdtemp(prefix="mlsale_stability_")


def go(section, driver, sets, timeout=600, out=False):
    """One run; classifies the outcome and records a CSV row."""
    extra = []
    if out:
        d = os.path.join(TMP, "run%d" % len(ROWS))
        os.makedirs(d, exist_ok=True)
        extra = ["--out", d, "--force"]
    summary, rc, cpu, wall, err = common.run(driver, sets, extra, timeout=timeout)
    r = {"section": section, "driver": driver, "rc": rc, "cpu_seconds": round(cpu, 3),
         "wall_seconds": round(wall, 3), "command": common.shell_line(driver, sets)}
    r.update({k: v for k, v in sets.items()})
    finite = True
    if summary:
        s = summary.get("statistics", {})
        r["steps"] = s.get("steps")
        r["t_reached"] = summary.get("t_end")
        r["velocity_rel_l2"] = summary.get("velocity_rel_l2")
        e = summary.get("errors", {})
        r["velocity_l2"] = e.get("velocity", {}).get("l2")
        r["density_l2"] = e.get("density", {}).get("l2")
        r["pressure_l2"] = e.get("pressure", {}).get("l2")
        drift = summary.get("conservation_drift") or []
        r["drift_max"] = max(drift) if drift else None
        mc = summary.get("method_choice", {})
        r["method"] = mc.get("method")
        r["dt_advective"] = mc.get("dt_advective")
        r["dt_viscous"] = mc.get("dt_viscous")
        for k in ("velocity_l2", "density_l2", "pressure_l2", "drift_max"):
            v = r.get(k)
            if v is not None and not (isinstance(v, (int, float)) and math.isfinite(v)):
                finite = False
    m = regex.search(r"last good state \(t = ([^)]*)\)", err)
    r["last_good_t"] = m.group(1) if m else ""
    if rc == 0 and summary and finite:
        r["outcome"] = "ok"
    elif rc in (4, 5) and ": error: " in err:
        r["outcome"] = "failed (exit %d)" % rc
        r["message"] = common.last_error_line(err).split(": error: ", 1)[-1]
        if out and not m:
            GAPS.append(r)
    elif rc == 2 and ": error: " in err:
        r["outcome"] = "config error"
        r["message"] = common.last_error_line(err).split(": error: ", 1)[-1]
    else:
        r["outcome"] = "BUG"
        r["message"] = "rc=%s, summary=%s, finite=%s, stderr tail: %s" % (
            rc, bool(summary), finite, err.strip()[-400:])
        BUGS.append(r)
    ROWS.append(r)
    print("  %-8s rc %-3s CPU %6.2f  %s %s" % (section, rc, cpu, r["outcome"],
                                              r["command"][len("build/bin/"):]), flush=True)
    return r


def cause(msg):
    """The cause of a numerical failure, without step, times and positions."""
    m = regex.search(r"system: (.*?)( at particle \d+|;|$)", msg)
    if m:
        return m.group(1)
    m = regex.search(r"\): ([^;\[]*)\[", msg)
    return m.group(1).strip() if m else short(msg, 80)


def short(msg, n=150):
    msg = msg or ""
    return msg if len(msg) <= n else msg[:n] + " ..."


# ---------------------------------------------------------------------------------------------
def step_vs_re(quick, md):
    """Largest stable fixed step, Taylor-Green 16^2, 100 fixed steps, explicit vs IMEX (order 3).
    Stable: exit 0 and velocity L2 error below the initial velocity norm sqrt(1/2)."""
    res, nsteps = 16, 100
    res_list = (0.01, 1, 100, 1000) if quick else (0.01, 0.1, 1, 10, 100, 1000)
    refine = 3 if quick else 5
    md.append("\n## Largest stable fixed step against Re\n")
    md.append("Taylor–Green, %d² lattice, Mach 0.1, %d fixed steps (t_end = %d dt), order 3 "
              "(explicit: Bogacki–Shampine; IMEX: ARK324L2SA, KLU). Stable: exit 0 and the "
              "velocity L2 error below the initial velocity norm (√½). Geometric bisection to a "
              "factor 2^(1/%d). dt_adv = min dx/(|u|+c), dt_visc = 0.35 dx²/ν_eff (the "
              "drivers' explicit limits).\n" % (res, nsteps, nsteps, 2 ** refine))
    md.append("| Re | dt_adv | dt_visc | explicit dt_max | /dt_adv | /dt_visc | first unstable "
              "(explicit) | IMEX dt_max | /dt_adv | first unstable (IMEX) | IMEX/explicit |")
    md.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for re in res_list:
        out = {}
        lim = None
        for method in ("explicit", "imex"):
            def stable(dt):
                st = {"resolution": res, "re": re, "integrator.method": method,
                      "integrator.fixed_dt": "%.6e" % dt, "t_end": "%.6e" % (nsteps * dt),
                      "output.progress_seconds": 0}
                if method == "imex":  # the table's KLU rows (auto picks gmres at 16^2 since
                    st["integrator.linear_solver"] = "direct"  # 15 Dec 2026)
                r = go("step", "taylor_green", st, timeout=300)
                good = r["outcome"] == "ok" and r.get("velocity_l2") is not None and \
                    r["velocity_l2"] < math.sqrt(0.5)
                why = "" if good else (cause(r["message"]) if r.get("message") else
                                       "velocity L2 %.3g" % r["velocity_l2"]
                                       if r.get("velocity_l2") is not None else r["outcome"])
                return good, r, why
            if lim is None:  # the explicit limits from a tiny probe run
                _, r0, _ = stable(1e-6)
                lim = (r0.get("dt_advective"), r0.get("dt_viscous"))
            dt_adv, dt_visc = lim
            dt = 0.25 * (min(dt_adv, dt_visc) if method == "explicit" else dt_adv)
            lo, hi, why_hi = None, None, ""
            for _ in range(12):  # bracket: double until unstable
                good, r, why = stable(dt)
                if good:
                    lo = dt
                    dt *= 2
                else:
                    hi, why_hi = dt, why
                    if lo is None:
                        dt /= 4
                        hi = None
                        continue
                    break
            for _ in range(refine if (lo and hi) else 0):
                mid = math.sqrt(lo * hi)
                good, r, why = stable(mid)
                if good:
                    lo = mid
                else:
                    hi, why_hi = mid, why
            out[method] = (lo, hi, why_hi)
        e, i = out["explicit"], out["imex"]
        f = lambda x: "-" if x is None else "%.3g" % x  # noqa: E731
        md.append("| %g | %.3g | %.3g | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            re, dt_adv, dt_visc, f(e[0]), f(e[0] and e[0] / dt_adv), f(e[0] and e[0] / dt_visc),
            short(e[2], 90), f(i[0]), f(i[0] and i[0] / dt_adv), short(i[2], 90),
            f(i[0] and e[0] and i[0] / e[0])))


def disorder(quick, md):
    jit = (0, 0.25, 0.45) if quick else (0, 0.1, 0.2, 0.3, 0.4, 0.45)
    seeds = (1, 2) if quick else (1, 2, 3)
    cases = [("taylor_green", "Taylor–Green Re = 100, 24², t = 0.1 (auto: explicit)",
              {"resolution": 24, "re": 100, "t_end": 0.1}, "velocity_rel_l2", ("", "fpm")),
             ("isentropic_vortex", "isentropic vortex 20², one period (t = 10)",
              {"resolution": 20, "t_end": 10}, "density_l2", ("",))]
    if quick:
        cases = cases[:1]
    md.append("\n## Particle disorder\n")
    md.append("Initial jitter of the lattice (fraction of the spacing), seeds %s. Error: mean "
              "over seeds (min–max); 'fail' counts runs that stopped.\n" %
              ", ".join(map(str, seeds)))
    for driver, title, base, key, presets in cases:
        for preset in presets:
            md.append("\n%s%s, error = %s:\n" % (title, ", --scheme " + preset if preset else
                                                  ", mls-sph-ale", key))
            md.append("| jitter | error mean | min | max | steps (mean) | fail | messages |")
            md.append("| --- | --- | --- | --- | --- | --- | --- |")
            for j in jit:
                rs = []
                for s in seeds:
                    st = dict(base, jitter=j, seed=s, **{"output.progress_seconds": 0})
                    if preset:
                        st["scheme.preset"] = preset
                    rs.append(go("jitter", driver, st, timeout=600))
                okr = [r for r in rs if r["outcome"] == "ok" and r.get(key) is not None]
                errs = [r[key] for r in okr]
                msgs = "; ".join(sorted(set(short(r.get("message"), 100) for r in rs
                                            if r["outcome"] != "ok")))
                md.append("| %g | %s | %s | %s | %s | %d/%d | %s |" % (
                    j, common.fmt(sum(errs) / len(errs)) if errs else "-",
                    common.fmt(min(errs)) if errs else "-", common.fmt(max(errs)) if errs else "-",
                    "%.0f" % (sum(r["steps"] for r in okr) / len(okr)) if okr else "-",
                    len(rs) - len(okr), len(rs), msgs))


def parse_history(err):
    h = []
    for m in regex.finditer(r"^t = (\S+)\s+density L2 (\S+)\s+velocity L2 (\S+)\s+pressure L2 "
                            r"(\S+)", err, regex.M):
        h.append(tuple(float(x) for x in m.groups()))
    return h


def long_runs(quick, md):
    md.append("\n## Long runs\n")
    periods = 5 if quick else 50
    st = {"resolution": 20, "t_end": 10 * periods, "output.interval": 10 * max(1, periods // 10),
          "output.progress_seconds": 0}
    summary, rc, cpu, wall, err = common.run("isentropic_vortex", st, timeout=1200)
    go_row = {"section": "long", "driver": "isentropic_vortex", "rc": rc, "cpu_seconds": cpu,
              "command": common.shell_line("isentropic_vortex", st)}
    hist = parse_history(err)
    md.append("Isentropic vortex, 20², %d periods (`%s`), exit %s, %s steps, %.0f CPU s. "
              "Conservation drift (relative, mass, momentum x, y, energy): %s.\n" % (
                  periods, go_row["command"], rc,
                  summary["statistics"]["steps"] if summary else "-", cpu,
                  ", ".join("%.1e" % d for d in summary["conservation_drift"]) if summary else "-"))
    md.append("| t (periods) | density L2 | velocity L2 | pressure L2 |")
    md.append("| --- | --- | --- | --- |")
    for t, d, v, p in hist:
        md.append("| %g | %.3e | %.3e | %.3e |" % (t / 10, d, v, p))
    if summary:
        e = summary["errors"]
        md.append("| %g (end) | %.3e | %.3e | %.3e |" % (summary["t_end"] / 10, e["density"]["l2"],
                                                         e["velocity"]["l2"],
                                                         e["pressure"]["l2"]))
    if rc != 0 or not summary:
        BUGS.append({"command": go_row["command"], "message": err[-400:]}) if rc not in (4, 5) \
            else None
    go_row.update({"outcome": "ok" if rc == 0 else "rc %s" % rc})
    ROWS.append(go_row)

    res = 24 if quick else 32
    re = 100
    t_end = math.log(1000) * re / (8 * math.pi ** 2)
    st = {"resolution": res, "re": re, "t_end": "%.6g" % t_end,
          "output.interval": "%.6g" % (t_end / 10), "output.progress_seconds": 0}
    summary, rc, cpu, wall, err = common.run("taylor_green", st, timeout=1200)
    cmd = common.shell_line("taylor_green", st)
    hist = parse_history(err)
    k = 2 * math.pi
    md.append("\nTaylor–Green, Re = %d, %d², until the velocity amplitude has fallen by 10³ "
              "(t = ln(1000) Re/(8π²) = %.4g; `%s`), exit %s, %s steps (%s), %.0f CPU s. "
              "Conservation drift: %s.\n" % (
                  re, res, t_end, cmd, rc, summary["statistics"]["steps"] if summary else "-",
                  summary["method_choice"]["method"] if summary else "-", cpu,
                  ", ".join("%.1e" % d for d in summary["conservation_drift"]) if summary else "-"))
    md.append("| t | amplitude e^{-8π²t/Re} | velocity L2 | relative velocity L2 |")
    md.append("| --- | --- | --- | --- |")
    for t, d, v, p in hist:
        amp = math.exp(-2 * k * k * t / re)
        md.append("| %.4g | %.3e | %.3e | %.3e |" % (t, amp, v, v / (amp * math.sqrt(0.5))))
    if summary:
        amp = math.exp(-2 * k * k * summary["t_end"] / re)
        md.append("| %.4g (end) | %.3e | %.3e | %.3e |" % (
            summary["t_end"], amp, summary["errors"]["velocity"]["l2"],
            summary["velocity_rel_l2"]))
    ROWS.append({"section": "long", "driver": "taylor_green", "rc": rc, "cpu_seconds": cpu,
                 "command": cmd, "outcome": "ok" if rc == 0 else "rc %s" % rc})
    if rc not in (0, 4, 5):
        BUGS.append({"command": cmd, "message": err[-400:]})
    md.append("\nCavity for 100 L/U after steady state: not run here; it restarts from the "
              "steady state of `bench/validation/cavity.sh re100-32` (the command is in "
              "docs/stability.md).\n")


def mach(quick, md):
    machs = (0.01, 0.05, 0.2, 0.5) if quick else (0.01, 0.02, 0.05, 0.1, 0.2, 0.5)
    res = 24 if quick else 32
    md.append("\n## Mach number at fixed Re\n")
    md.append("Taylor–Green, Re = 100, %d², t = 0.1, `integrator.method=auto`; relative L2 "
              "velocity error against the incompressible solution (which carries an O(Ma²) "
              "model floor), steps and CPU seconds.\n" % res)
    md.append("| Mach | error, thornber | error, none | none / thornber | steps | CPU s "
              "thornber | CPU s none | method |")
    md.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for m in machs:
        rs = {}
        for lm in ("thornber", "none"):
            rs[lm] = go("mach", "taylor_green", {"resolution": res, "re": 100, "t_end": 0.1,
                                                 "mach": m, "scheme.low_mach": lm,
                                                 "output.progress_seconds": 0}, timeout=900)
        t, n = rs["thornber"], rs["none"]
        ratio = (n["velocity_rel_l2"] / t["velocity_rel_l2"]
                 if t.get("velocity_rel_l2") and n.get("velocity_rel_l2") else None)
        md.append("| %g | %s | %s | %s | %s | %.3g | %.3g | %s |" % (
            m, common.fmt(t.get("velocity_rel_l2")), common.fmt(n.get("velocity_rel_l2")),
            common.fmt(ratio), t.get("steps"), t["cpu_seconds"], n["cpu_seconds"],
            t.get("method")))


def moving(quick, md):
    t_end = 30 if quick else 100
    res = 20
    runs = [("ale, shifting %g" % b, {"scheme.transport": "ale", "scheme.shifting": b})
            for b in ((0.02, 0.2, 0.5) if quick else (0.02, 0.1, 0.2, 0.35, 0.5))]
    runs += [("lagrangian", {"scheme.transport": "lagrangian"}),
             # small support: the moving cloud runs out of neighbours (singular MLS matrix)
             ("lagrangian, h/dx 0.85", {"scheme.transport": "lagrangian",
                                        "scheme.h_over_dx": 0.85})]
    if not quick:
        runs += [("lagrangian, jitter 0.45", {"scheme.transport": "lagrangian", "jitter": 0.45}),
                 ("ale 0.5, jitter 0.45", {"scheme.transport": "ale", "scheme.shifting": 0.5,
                                           "jitter": 0.45}),
                 ("lagrangian, degree 3", {"scheme.transport": "lagrangian", "scheme.degree": 3})]
        runs += [("--scheme %s (its own transport)" % p, {"scheme.preset": p})
                 for p in ("fvpm", "sph-ale", "gizmo-mfv")]
    md.append("\n## Moving clouds: ALE with strong shifting, Lagrangian\n")
    md.append("Isentropic vortex, %d², to t = %d (%d periods) or until the run stops; each run "
              "with `--out` so the last good state is written on failure.\n" % (
                  res, t_end, t_end // 10))
    md.append("| transport | outcome | t reached (last good) | steps | density L2 at end | CPU s | "
              "failing step, dt | last good state written | message (cause) |")
    md.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for label, extra in runs:
        st = dict({"resolution": res, "t_end": t_end, "output.progress_seconds": 0}, **extra)
        r = go("moving", "isentropic_vortex", st, timeout=900, out=True)
        msg, where = r.get("message") or "", "-"
        m = regex.match(r"time integration failed in step (\d+) from t = \S+ \(dt = ([^,]+), "
                        r"failing evaluation at t = [^)]*\): (.*)", msg)
        if m:
            where, msg = "%s, %.3g" % (m.group(1), float(m.group(2))), m.group(3)
        msg = msg.split("; ARKODE:")[0]  # ARKODE's own text repeats the cause
        md.append("| %s | %s | %s | %s | %s | %.3g | %s | %s | %s |" % (
            label, r["outcome"], r.get("t_reached") or r.get("last_good_t") or "-",
            r.get("steps") or "-", common.fmt(r.get("density_l2")), r["cpu_seconds"], where,
            "-" if r["outcome"] == "ok" else ("yes" if r.get("last_good_t") else "**no**"),
            short(msg, 200).replace("|", "/")))


SECTIONS = {"step": step_vs_re, "jitter": disorder, "long": long_runs, "mach": mach,
            "moving": moving}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the <10-minute variant")
    ap.add_argument("--only", default=",".join(SECTIONS), help="comma-separated sections: %s" %
                    ", ".join(SECTIONS))
    a = ap.parse_args()
    common.need_build(["taylor_green", "isentropic_vortex"])
    mode = "quick" if a.quick else "full"
    md = ["# stability suite (%s): `/usr/bin/python3 bench/stability/run.py%s`" % (
        mode, " --quick" if a.quick else "")]
    try:
        for name in a.only.split(","):
            print("== %s" % name, flush=True)
            SECTIONS[name](a.quick, md)
    finally:
        shutil.rmtree(TMP, ignore_errors=True)
    md.append("\nTotal CPU: %.0f s over %d runs." % (
        sum(float(r.get("cpu_seconds") or 0) for r in ROWS), len(ROWS)))
    md.append("\nRuns that did not end in success or a clear error message (bugs): %d" %
              len(BUGS))
    for b in BUGS:
        md.append("- `%s`: %s" % (b["command"], short(b.get("message"), 400)))
    md.append("\nRuns that stopped with a clear message but wrote no last good state: %d" %
              len(GAPS))
    for b in GAPS:
        md.append("- `%s`: exit %s, %s" % (b["command"], b["rc"], short(b.get("message"), 300)))
    text = "\n".join(md) + "\n"
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    suffix = "" if a.only == ",".join(SECTIONS) else "_" + a.only.replace(",", "_")
    with open(os.path.join(HERE, "results", mode + suffix + ".md"), "w") as f:
        f.write(text)
    cols = sorted(set(k for r in ROWS for k in r), key=lambda k: (k != "section", k != "command",
                                                                  k))
    common.write_csv(os.path.join(HERE, "results", mode + suffix + ".csv"), ROWS, cols)
    print(text)
    return 1 if BUGS else 0


if __name__ == "__main__":
    sys.exit(main())
