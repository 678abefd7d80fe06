"""Plot particle values of a snapshot along one coordinate, with the exact solution when the
driver stored it (fields exact_*), from an mlsale HDF5 file.

    python3 -m mlsale_tools plot-profile out/sod.h5 --fields density velocity pressure --axis 0 -o sod.png
"""
import numpy as np

from .h5 import ToolError, open_file, snapshot
from .plotting import plt


def add_arguments(ap):
    ap.add_argument("file")
    ap.add_argument("--snapshot", type=int, default=-1, help="index (default: last complete)")
    ap.add_argument("--fields", nargs="+", default=["density", "velocity", "pressure"])
    ap.add_argument("--axis", type=int, default=0, help="coordinate along which to plot")
    ap.add_argument("--component", type=int, default=0, help="vector component to plot")
    ap.add_argument("-o", "--output", required=True)


def run(a):
    with open_file(a.file) as f:
        g = snapshot(f, a.snapshot, a.file)
        for name in a.fields:
            if name not in g:
                raise ToolError(f"unknown field '{name}' in '{a.file}' (fields: {', '.join(sorted(g))})")
        t = float(g.attrs["time"])
        x = g["position"][...].reshape(len(g["position"]), -1)[:, a.axis]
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
