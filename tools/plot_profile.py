#!/usr/bin/python3
"""Plot particle values of a snapshot along one coordinate, with the exact solution when the
driver stored it (fields exact_*), from an mlsale HDF5 file.

    tools/plot_profile.py out/sod.h5 --fields density velocity pressure --axis 0 -o docs/img/sod.png
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--snapshot", type=int, default=-1, help="index (default: last complete)")
    ap.add_argument("--fields", nargs="+", default=["density", "velocity", "pressure"])
    ap.add_argument("--axis", type=int, default=0, help="coordinate along which to plot")
    ap.add_argument("--component", type=int, default=0, help="vector component to plot")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()

    with h5py.File(a.file, "r") as f:
        names = sorted(k for k in f["snapshots"] if f["snapshots"][k].attrs.get("complete", 0) == 1)
        g = f["snapshots"][names[a.snapshot]]
        t = float(g.attrs["time"])
        x = g["position"][:, a.axis]
        order = np.argsort(x, kind="stable")
        fig, axes = plt.subplots(1, len(a.fields), figsize=(4.2 * len(a.fields), 3.4))
        axes = np.atleast_1d(axes)
        for ax, name in zip(axes, a.fields):
            v = g[name][:]
            if v.ndim == 2:
                v = v[:, a.component]
            ax.plot(x[order], v[order], ".", ms=2, label="mlsale")
            if "exact_" + name in g:
                e = g["exact_" + name][:]
                if e.ndim == 2:
                    e = e[:, a.component]
                ax.plot(x[order], e[order], "k-", lw=1, label="exact")
            ax.set_xlabel("xyz"[a.axis])
            ax.set_title(name)
            ax.grid(alpha=0.3)
        axes[0].legend()
        fig.suptitle(f"{f.attrs.get('case', '')}  t = {t:.4g}")
        fig.tight_layout()
        fig.savefig(a.output, dpi=130)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
