#!/usr/bin/python3
"""Convergence histories of steady solves (integrator.method = steady) from mlsale HDF5 output:
the largest relative residual against wall seconds, one curve per run, and optionally each
equation's residual of one run.

    tools/plot_steady.py -o steady_history.png LABEL=run.h5 [LABEL=run.h5 ...]
    tools/plot_steady.py --equations -o cavity_equations.png run.h5

The series is `steady_residual_history` (columns: iteration, wall_seconds, cfl, residual,
residual_<equation>..., gmres_iterations; docs/steady.md, docs/output.md).
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def history(path):
    with h5py.File(path, "r") as f:
        d = f["series"]["steady_residual_history"]
        cols = [c.decode() if isinstance(c, bytes) else str(c) for c in d.attrs["columns"]]
        return cols, np.array(d[:])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("runs", nargs="+", help="LABEL=file.h5 (or file.h5 with --equations)")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--equations", action="store_true", help="each equation of one run")
    ap.add_argument("--iterations", action="store_true", help="x axis: iterations, not seconds")
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    if a.equations:
        cols, h = history(a.runs[0].split("=")[-1])
        x = h[:, 0] if a.iterations else h[:, 1]
        for k, c in enumerate(cols):
            if c.startswith("residual_"):
                ax.semilogy(x, np.maximum(h[:, k], 1e-16), marker=".", label=c[len("residual_"):])
    else:
        for run in a.runs:
            label, path = run.split("=", 1) if "=" in run else (run, run)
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


if __name__ == "__main__":
    main()
