"""Convergence histories of steady solves (integrator.method = steady) from mlsale HDF5 output:
the largest relative residual against wall seconds, one curve per run, and optionally each
equation's residual of one run.

    python3 -m mlsale_tools plot-steady -o steady_history.png LABEL=run.h5 [LABEL=run.h5 ...]
    python3 -m mlsale_tools plot-steady --equations -o cavity_equations.png run.h5

The series is `steady_residual_history` (columns: iteration, wall_seconds, cfl, residual,
residual_<equation>..., gmres_iterations; docs/steady.md, docs/output.md).
"""
import os

import numpy as np

from .h5 import open_file, series
from .plotting import plt



def history(path):
    with open_file(path) as f:
        return series(f, "steady_residual_history", path)


def add_arguments(ap):
    ap.add_argument("runs", nargs="+", help="LABEL=file.h5 (or file.h5 with --equations)")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--equations", action="store_true", help="each equation of one run")
    ap.add_argument("--iterations", action="store_true", help="x axis: iterations, not seconds")


def split_run(run):
    # A plain path that exists wins over LABEL=path, so file names with '=' still work.
    if "=" in run and not os.path.exists(run):
        return run.split("=", 1)
    return run, run


def run(a):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    if a.equations:
        cols, h = history(split_run(a.runs[0])[1])
        x = h[:, 0] if a.iterations else h[:, 1]
        for k, c in enumerate(cols):
            if c.startswith("residual_"):
                ax.semilogy(x, np.maximum(h[:, k], 1e-16), marker=".", label=c[len("residual_"):])
    else:
        for r in a.runs:
            label, path = split_run(r)
            cols, h = history(path)
            x = h[:, 0] if a.iterations else h[:, 1]
            ax.semilogy(x, h[:, cols.index("residual")], marker=".", label=label)
    ax.set_xlabel("iteration" if a.iterations else "wall seconds (one thread)")
    ax.set_ylabel("relative residual")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print("wrote", a.output)
