"""Cavity plots from mlsale HDF5 output: centreline profiles against Ghia, Ghia & Shin (1982),
the velocity field with the stream-function minimum, and the steady-state residual history.

    python3 -m mlsale_tools plot-cavity RESULTS_DIR OUTPUT_DIR IMAGE_DIR
        RESULTS_DIR: cavity-<run>.json summary lines (bench/validation/cavity.sh)
        OUTPUT_DIR:  cavity-<run>/cavity.h5
        IMAGE_DIR:   writes cavity_re<Re>_profiles.png, cavity_residual.png, cavity_re<Re>_field.png
    python3 -m mlsale_tools plot-cavity --file out/cavity.h5 -o cavity.png   (one run's profiles)

Ghia's points come from the series the driver stored (ghia_u, ghia_v), so the plot shows
exactly the values the error measure used.
"""
import glob
import json
import os
import re
from collections import defaultdict

import numpy as np

from .h5 import ToolError, open_file, snapshot
from .plotting import plt


def series(f, name):
    return f["series"][name][:] if "series" in f and name in f["series"] else None


def profiles(ax_u, ax_v, f, label, ghia=True):
    cu, cv = series(f, "centreline_u"), series(f, "centreline_v")
    ax_u.plot(cu[:, 1], cu[:, 0], "-", lw=1.2, label=label)
    ax_v.plot(cv[:, 0], cv[:, 1], "-", lw=1.2, label=label)
    gu, gv = series(f, "ghia_u"), series(f, "ghia_v")
    if ghia and gu is not None:
        ax_u.plot(gu[:, 1], gu[:, 0], "ko", mfc="none", ms=5, label="Ghia et al. 1982")
        ax_v.plot(gv[:, 0], gv[:, 1], "ko", mfc="none", ms=5, label="Ghia et al. 1982")


def style(ax_u, ax_v, title):
    ax_u.set_xlabel("u / U at x = 0.5")
    ax_u.set_ylabel("y / L")
    ax_v.set_xlabel("x / L")
    ax_v.set_ylabel("v / U at y = 0.5")
    for ax in (ax_u, ax_v):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    ax_u.set_title(title, fontsize=9, loc="left")


def field_plot(path, out):
    with open_file(path) as f:
        g = snapshot(f, -1, path)
        x, u = g["position"][:], g["velocity"][:]
        s = f["summary"].attrs
        fig, ax = plt.subplots(figsize=(4.6, 4.2))
        speed = np.hypot(u[:, 0], u[:, 1])
        sc = ax.tricontourf(x[:, 0], x[:, 1], speed, levels=24, cmap="viridis")
        n = int(round(np.sqrt(len(x))))
        stride = max(1, n // 24)  # about 24 arrows across on a lattice
        ij = np.arange(len(x))
        pick = ((ij // n) % stride == 0) & ((ij % n) % stride == 0)
        ax.quiver(x[pick, 0], x[pick, 1], u[pick, 0], u[pick, 1], color="w", scale=10, width=0.003)
        if "vortex_x" in s:
            ax.plot([s["vortex_x"]], [s["vortex_y"]], "r+", ms=12, mew=2, label="psi minimum")
            ax.legend(fontsize=7, loc="lower right")
        fig.colorbar(sc, ax=ax, label="|u| / U")
        ax.set_aspect("equal")
        ax.set_title(f"Re {s['re']:.0f}, {len(x)} particles, t = {g.attrs['time']:.1f}", fontsize=9)
        fig.tight_layout()
        fig.savefig(out, dpi=130)
        plt.close(fig)


def add_arguments(ap):
    ap.add_argument("dirs", nargs="*", help="RESULTS_DIR OUTPUT_DIR IMAGE_DIR")
    ap.add_argument("--file", help="one run's cavity.h5")
    ap.add_argument("-o", "--output")


def run(a):
    if a.file:
        fig, (au, av) = plt.subplots(1, 2, figsize=(9, 4))
        with open_file(a.file) as f:
            if series(f, "centreline_u") is None or series(f, "centreline_v") is None:
                raise ToolError(f"series centreline_u/centreline_v missing in '{a.file}' (not a cavity run?)")
            profiles(au, av, f, "mlsale")
        style(au, av, os.path.basename(a.file))
        fig.tight_layout()
        fig.savefig(a.output or "cavity.png", dpi=130)
        print("wrote", a.output or "cavity.png")
        return
    if len(a.dirs) != 3:
        raise ToolError("plot-cavity takes RESULTS_DIR OUTPUT_DIR IMAGE_DIR, or --file FILE")
    results, outputs, images = a.dirs
    os.makedirs(images, exist_ok=True)
    runs = defaultdict(list)  # (re, lid) -> [(n, run, summary)]
    for js in sorted(glob.glob(os.path.join(results, "cavity-*.json"))):
        run = os.path.basename(js)[len("cavity-"):-len(".json")]
        m = re.match(r"re(\d+)-(\d+)((?:-[\w.]+)*)$", run)
        h5 = os.path.join(outputs, "cavity-" + run, "cavity.h5")
        if not m or not os.path.exists(h5):
            continue
        text = open(js).read().strip()
        if not text:  # still running, or failed before its summary
            continue
        summary = json.loads(text)
        opts = [o for o in m.group(3).split("-") if o]
        # options: the lid, m<Mach> (its own group), t<end>/s<tolerance> (run controls only)
        lid = next((o for o in opts if o in ("uniform", "regularized")), "uniform")
        mach = next((o[1:] for o in opts if o.startswith("m")), None)
        if mach:  # a lid-Mach variant: its own group, so it gets its own plot
            lid += "-mach" + mach
        low_mach = next((o[1:] for o in opts if o.startswith("l")), None)
        if low_mach:  # a scheme.low_mach variant: its own group too
            lid += "-" + low_mach
        runs[(int(m.group(1)), lid)].append((int(m.group(2)), run, summary, h5))
    fig_r, ax_r = plt.subplots(figsize=(5.5, 3.6))
    for (re_, lid), lst in sorted(runs.items()):
        lst.sort()
        fig, (au, av) = plt.subplots(1, 2, figsize=(9, 4))
        for k, (n, run, summary, h5) in enumerate(lst):
            dev = summary.get("ghia_max_deviation")
            label = f"{n}$^2$" + (f", max dev {dev:.4f} U" if dev is not None else "")
            with open_file(h5) as f:
                profiles(au, av, f, label, ghia=(k == len(lst) - 1))
                r = series(f, "steady_residual")
                if r is not None:
                    ax_r.semilogy(r[:, 0], r[:, 1], label=f"Re {re_} {lid} {n}$^2$")
        style(au, av, f"lid-driven cavity, Re {re_}, {lid} lid")
        fig.tight_layout()
        suffix = "" if lid == "uniform" else "_" + lid
        fig.savefig(os.path.join(images, f"cavity_re{re_}{suffix}_profiles.png"), dpi=130)
        plt.close(fig)
        if lid == "uniform":
            field_plot(lst[-1][3], os.path.join(images, f"cavity_re{re_}_field.png"))
    # The table of docs/cases/cavity.md, from the summary lines.
    print("| Re | lid | particles | steady at t U/L | final residual | max deviation from Ghia / U "
          "| vortex centre | psi_min | steps | CPU s |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for (re_, lid), lst in sorted(runs.items()):
        for n, run, s_, h5 in sorted(lst):
            dev = s_.get("ghia_max_deviation")
            vc = s_.get("vortex_center", [float("nan")] * 2)
            steady = f"{s_['steady_time']:g}" if s_.get("steady") else f"not by {s_.get('t_end', 0):g}"
            print(f"| {re_} | {lid} | {n}² | {steady} | {s_.get('steady_residual', float('nan')):.2e} | "
                  + (f"{dev:.4f}" if dev is not None else "–")
                  + f" | ({vc[0]:.4f}, {vc[1]:.4f}) | {s_.get('psi_min', float('nan')):.5f} | "
                  f"{s_['statistics']['steps']} | {s_.get('cpu_seconds', float('nan')):.0f} |")
    ax_r.set_xlabel("t U / L")
    ax_r.set_ylabel("||u(t) - u(t - 0.5)|| / (0.5 ||u||)")
    ax_r.grid(alpha=0.3, which="both")
    ax_r.legend(fontsize=7)
    fig_r.tight_layout()
    fig_r.savefig(os.path.join(images, "cavity_residual.png"), dpi=130)

