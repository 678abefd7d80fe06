"""Any stored series of a run (forces, errors, residual histories), one panel per series: the
first column on the x axis, every other column a curve.

    python3 -m mlsale_tools plot-series out/cylinder.h5 --series forces -o forces.png
    python3 -m mlsale_tools plot-series out/cavity.h5 -o series.png      (every series)

A panel gets a logarithmic y axis when its nonzero values (all curves together) are positive
and span more than two decades (residuals, errors; zeros are then not drawn); a negative value
keeps it linear. --columns picks the curves, e.g. --columns residual for a steady history.
"""
import numpy as np

from .h5 import ToolError, open_file, series, series_names
from .plotting import plt


def add_arguments(ap):
    ap.add_argument("file")
    ap.add_argument("--series", nargs="+", metavar="NAME", help="default: every series")
    ap.add_argument("--columns", nargs="+", metavar="COLUMN", help="only these columns (y)")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--allow-empty", action="store_true",
                    help="a file without series is not an error: print so, write nothing")


def spans_decades(y):
    """Log scale: the nonzero values all positive and more than two decades apart (zeros, such
    as a first row's iteration count, are left out of a log plot rather than forcing linear)."""
    y = y[np.isfinite(y) & (y != 0)]
    return y.size > 0 and y.min() > 0 and y.max() / y.min() > 100.0


def run(a):
    with open_file(a.file) as f:
        names = a.series or series_names(f)
        if not names:
            if a.allow_empty:
                print(f"{a.file}: no series, nothing plotted")
                return
            raise ToolError(f"file '{a.file}' has no series")
        data = [(n,) + series(f, n, a.file) for n in names]
        case = f.attrs.get("case", "")
    ncol = min(2, len(data))
    nrow = (len(data) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(5.2 * ncol, 3.4 * nrow), squeeze=False)
    for ax in axes.flat[len(data):]:
        ax.set_visible(False)
    for ax, (name, cols, v) in zip(axes.flat, data):
        if v.shape[1] == 1:  # a single column: against the row number
            x, ys, xlabel = np.arange(len(v)), [(cols[0], v[:, 0])], "row"
        else:
            x, xlabel = v[:, 0], cols[0]
            ys = [(c, v[:, k]) for k, c in enumerate(cols) if k > 0 and (not a.columns or c in a.columns)]
        if not ys:
            raise ToolError(f"series '{name}' has none of the columns {', '.join(a.columns)} "
                            f"(columns: {', '.join(cols)})")
        log = spans_decades(np.concatenate([y for _, y in ys]))
        for c, y in ys:
            if log:
                y = np.where(y > 0, y, np.nan)
            ax.plot(x, y, marker="." if len(x) < 60 else None, ms=3, lw=1, label=c)
        if log:
            ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_title(name, fontsize=9, loc="left")
        ax.grid(alpha=0.3, which="both")
        if len(ys) > 1 or v.shape[1] == 1:
            ax.legend(fontsize=7)
        else:
            ax.set_ylabel(ys[0][0])
    fig.suptitle(case, fontsize=9)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    plt.close(fig)
    print("wrote", a.output)
