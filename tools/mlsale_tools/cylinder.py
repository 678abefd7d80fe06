"""Cylinder plots from mlsale HDF5 output: drag and lift history (series `forces`), the wall shear
along the body (series `wall_shear`), and the velocity field near the body (last snapshot).

    python3 -m mlsale_tools plot-cylinder out/cylinder.h5 -o docs/img/cylinder_re20
        (writes *_forces.png, *_field.png)
"""
import numpy as np

from .h5 import ToolError, open_file, series, snapshot
from .plotting import plt


def add_arguments(ap):
    ap.add_argument("file")
    ap.add_argument("-o", "--output", required=True, help="prefix of the PNG files")
    ap.add_argument("--summary-from", help="take cd, recirculation length and separation angle from "
                    "this file's /summary (a re-evaluation of the same final state)")


def run(a):
    src = a.summary_from or a.file
    with open_file(src) as f:
        s = dict(f["summary"].attrs) if "summary" in f else {}
    for key in ("cd", "separation_angle_deg", "recirculation_length"):
        if key not in s:
            raise ToolError(f"summary key '{key}' missing in '{src}' (not a cylinder run?)")
    with open_file(a.file) as f:
        forces = series(f, "forces", a.file)[1]
        shear = series(f, "wall_shear", a.file)[1]
        g = snapshot(f, -1, a.file)
        x, u, t = g["position"][:], g["velocity"][:], float(g.attrs["time"])

    fig, (ax, aw) = plt.subplots(1, 2, figsize=(10, 3.6))
    ax.plot(forces[:, 0], forces[:, 1], label="$C_d$")
    ax.plot(forces[:, 0], forces[:, 2], "--", lw=0.8, label="$C_d$ pressure")
    ax.plot(forces[:, 0], forces[:, 3], ":", lw=0.8, label="$C_d$ viscous")
    ax.plot(forces[:, 0], forces[:, 4], label="$C_l$")
    ax.set_xlabel("t U / D")
    ax.set_ylim(min(-0.5, forces[len(forces) // 10:, 4].min() * 1.2), max(4.0, 0.0))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(f"cd = {s['cd']:.4f} at t = {t:.1f}", fontsize=9, loc="left")
    order = np.argsort(shear[:, 0])
    aw.plot(shear[order, 0], shear[order, 1], ".-", ms=3)
    aw.axhline(0, color="k", lw=0.6)
    aw.set_xlabel("theta (deg, 0 = rear)")
    aw.set_ylabel("wall shear")
    aw.grid(alpha=0.3)
    aw.set_title(f"separation {s['separation_angle_deg']:.1f} deg from the rear", fontsize=9,
                 loc="left")
    fig.tight_layout()
    fig.savefig(a.output + "_forces.png", dpi=130)
    plt.close(fig)

    near = (x[:, 0] > -2) & (x[:, 0] < 6) & (np.abs(x[:, 1]) < 2.5)
    fig, ax = plt.subplots(figsize=(8, 3.8))
    tc = ax.tricontourf(x[near, 0], x[near, 1], u[near, 0], levels=30, cmap="RdBu_r")
    ax.tricontour(x[near, 0], x[near, 1], u[near, 0], levels=[0.0], colors="k", linewidths=0.8)
    ax.add_patch(plt.Circle((0, 0), 0.5, color="0.3"))
    fig.colorbar(tc, ax=ax, label="u / U (black: u = 0)")
    ax.set_aspect("equal")
    ax.set_xlim(-2, 6)
    ax.set_ylim(-2.5, 2.5)
    ax.set_title(f"recirculation length {s['recirculation_length']:.3f} D, t = {t:.1f}", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.output + "_field.png", dpi=130)
    plt.close(fig)
    print("wrote", a.output + "_forces.png", a.output + "_field.png")
