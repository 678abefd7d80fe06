#!/usr/bin/env python3
"""What `integrator.method = auto` picks, and what it costs against the better of the two (issue 4).

For Re = 0.01, 0.1, 1, 10 and 100, on two cases with their default settings otherwise:
  taylor_green  32^2 lattice, Mach 0.1, to one e-fold of the decay (t_end = 0.0127 Re)
  poiseuille    40 across, Mach 0.1, to 0.5 diffusion times (the case's default)
each run three times: integrator.method = explicit, imex, auto. The table gives CPU seconds, the
relative L2 velocity error of each, what auto chose, and auto's CPU against the cheaper of
explicit and imex (the issue asks for at least 0.8: "auto is never slower than 0.8x the better").

Usage (repository root, after `./mlsale build`):
  /usr/bin/python3 bench/auto_choice/run.py      # about 6 CPU minutes on this project's machine
Writes bench/auto_choice/results/auto_choice.csv and prints the markdown table of
docs/viscous.md. One thread per run.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "work_precision"))
import common  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
RES = (0.01, 0.1, 1, 10, 100)
CASES = (("taylor_green", lambda re: {"resolution": 32, "re": re, "t_end": round(0.0127 * re, 6)}),
         ("poiseuille", lambda re: {"resolution": 40, "re": re}))
COLUMNS = ["case", "re", "method", "chosen", "steps", "rhs_explicit_evals", "rhs_implicit_evals",
           "cpu_seconds", "velocity_rel_l2", "rc", "command"]


def main():
    common.need_build([c for c, _ in CASES])
    rows = []
    for case, sets_of in CASES:
        for re in RES:
            for method in ("explicit", "imex", "auto"):
                st = dict(sets_of(re), **{"integrator.method": method})
                summary, rc, cpu, wall, err = common.run(case, st)
                s = summary or {}
                stats = s.get("statistics", {})
                chosen = s.get("method_choice", {}).get("method", method)
                rows.append({"case": case, "re": re, "method": method, "chosen": chosen,
                             "steps": stats.get("steps"),
                             "rhs_explicit_evals": stats.get("rhs_explicit_evals"),
                             "rhs_implicit_evals": stats.get("rhs_implicit_evals"),
                             "cpu_seconds": round(cpu, 3),
                             "velocity_rel_l2": s.get("velocity_rel_l2"), "rc": rc,
                             "command": common.shell_line(case, st)})
                print("%-12s Re %-5g %-8s -> %-8s CPU %7.2f s err %s rc %s" % (
                    case, re, method, chosen, cpu, common.fmt(s.get("velocity_rel_l2")), rc),
                    flush=True)
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    common.write_csv(os.path.join(HERE, "results", "auto_choice.csv"), rows, COLUMNS)
    print("\n| case | Re | explicit CPU s (error) | imex CPU s (error) | auto picks | auto CPU s "
          "| auto / better |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    worst = None
    for case, _ in CASES:
        for re in RES:
            r = {x["method"]: x for x in rows if x["case"] == case and x["re"] == re}
            best = min(r["explicit"]["cpu_seconds"], r["imex"]["cpu_seconds"])
            ratio = best / r["auto"]["cpu_seconds"]
            worst = ratio if worst is None else min(worst, ratio)
            print("| %s | %g | %.2f (%s) | %.2f (%s) | %s | %.2f | %.2f |" % (
                case, re, r["explicit"]["cpu_seconds"], common.fmt(r["explicit"]["velocity_rel_l2"]),
                r["imex"]["cpu_seconds"], common.fmt(r["imex"]["velocity_rel_l2"]),
                r["auto"]["chosen"], r["auto"]["cpu_seconds"], ratio))
    print("\nworst auto / better: %.2f (target >= 0.8)" % worst)


if __name__ == "__main__":
    main()
