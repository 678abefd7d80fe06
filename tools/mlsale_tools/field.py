"""The particles of one snapshot coloured by a field, for any run.

    python3 -m mlsale_tools plot-field out/cavity.h5 --field speed -o cavity_speed.png
    python3 -m mlsale_tools plot-field out/sod.h5 --field density --snapshot 0 -o sod_t0.png

--field: speed (= |velocity|), or the name of any stored field (density, pressure,
temperature, exact_density, ...); a field with several components is shown as its magnitude
unless one is picked with NAME:K (velocity:0 = u). 2-D and 3-D runs draw the particles at
their positions (3-D: projected on --axes, default 0 1), 1-D runs draw the field against x.
Boundary particles (kind != 0) are drawn too, ringed in grey.
"""
import numpy as np

from .h5 import ToolError, open_file, snapshot
from .plotting import plt


def add_arguments(ap):
    ap.add_argument("file")
    ap.add_argument("--field", default="speed", help="speed, density, pressure, NAME or NAME:K")
    ap.add_argument("--snapshot", type=int, default=-1, help="index (default: last complete)")
    ap.add_argument("--axes", type=int, nargs=2, default=[0, 1], help="coordinates drawn (3-D)")
    ap.add_argument("--cmap", default="viridis")
    ap.add_argument("--xlim", type=float, nargs=2, metavar=("MIN", "MAX"), help="zoom (2-D, 3-D)")
    ap.add_argument("--ylim", type=float, nargs=2, metavar=("MIN", "MAX"))
    ap.add_argument("-o", "--output", required=True)


def field_values(g, field, path):
    """The values to colour by, and a label; `field` as documented above."""
    name, _, comp = field.partition(":")
    if name == "speed":
        name, comp = "velocity", ""
    if name not in g:
        fields = ", ".join(["speed"] + sorted(g))
        raise ToolError(f"unknown field '{name}' in '{path}' (fields: {fields})")
    v = np.asarray(g[name][...], dtype=float).reshape(g[name].shape[0], -1)
    if comp:
        if not comp.isdigit() or int(comp) >= v.shape[1]:
            raise ToolError(f"field '{name}' has no component '{comp}' (components: 0..{v.shape[1] - 1})")
        return v[:, int(comp)], f"{name}[{comp}]"
    if v.shape[1] == 1:
        return v[:, 0], name
    return np.linalg.norm(v, axis=1), "speed" if field == "speed" else f"|{name}|"


def run(a):
    with open_file(a.file) as f:
        g = snapshot(f, a.snapshot, a.file)
        values, label = field_values(g, a.field, a.file)
        if "position" not in g:
            raise ToolError(f"snapshot of '{a.file}' has no positions")
        x = np.asarray(g["position"][...]).reshape(len(values), -1)
        kind = g["kind"][...] if "kind" in g else np.zeros(len(values), dtype=int)
        volume = g["volume"][...] if "volume" in g else None
        t = float(g.attrs["time"])
        case = f.attrs.get("case", "")
    dim = x.shape[1]
    title = f"{case}  {label}  t = {t:.4g}  ({len(values)} particles)"
    wall = kind != 0
    if dim == 1:
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
        order = np.argsort(x[:, 0], kind="stable")
        ax.plot(x[order, 0], values[order], ".", ms=2.5)
        ax.set_xlabel("x")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.set_title(title, fontsize=9)
        fig.tight_layout()
    else:
        i, j = a.axes
        if max(i, j) >= dim:
            raise ToolError(f"--axes {i} {j}: the run is {dim}-D")
        xi, xj = x[:, i], x[:, j]
        keep = np.ones(len(values), dtype=bool)
        for lim, c in ((a.xlim, xi), (a.ylim, xj)):
            if lim:
                keep &= (c >= min(lim)) & (c <= max(lim))
        if not keep.any():
            raise ToolError("no particle inside --xlim/--ylim")
        wi, wj = np.ptp(xi[keep]) or 1.0, np.ptp(xj[keep]) or 1.0
        width = 6.0
        height = min(9.0, max(2.5, width * wj / wi))
        fig, ax = plt.subplots(figsize=(width + 1.2, height))
        # Each particle a disc about its own spacing across: V^(1/dim) from the stored volume
        # (graded clouds get small discs where they are fine), else the mean spacing.
        if volume is not None and np.all(volume > 0):
            spacing = np.asarray(volume, dtype=float) ** (1.0 / dim)
        else:
            spacing = np.full(len(values), np.sqrt(wi * wj / keep.sum()))
        # 3-D: the particles nearest along the third axis drawn last (on top).
        order = np.argsort(x[:, 3 - i - j], kind="stable") if dim == 3 else np.arange(len(values))
        order = order[keep[order]]
        sc = ax.scatter(xi[order], xj[order], c=values[order], cmap=a.cmap, marker="o", linewidths=0)
        rim = order[wall[order]]
        ring = ax.scatter(xi[rim], xj[rim], facecolors="none", edgecolors="0.5", linewidths=0.4)
        fig.colorbar(sc, ax=ax, label=label, shrink=min(1.0, max(0.4, 1.3 * wj / wi)))
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("xyz"[i])
        ax.set_ylabel("xyz"[j])
        ax.set_aspect("equal")
        pad = 0.5 * spacing[keep].max()
        ax.set_xlim(xi[keep].min() - pad, xi[keep].max() + pad)
        ax.set_ylim(xj[keep].min() - pad, xj[keep].max() + pad)
        fig.tight_layout()
        fig.canvas.draw()
        # Data units to points (s is in points^2), measured once the layout is fixed.
        p0, p1 = ax.transData.transform([(0.0, 0.0), (1.0, 0.0)])
        per_unit = (p1[0] - p0[0]) * 72.0 / fig.dpi
        sc.set_sizes((0.9 * spacing[order] * per_unit) ** 2)
        ring.set_sizes((0.9 * spacing[rim] * per_unit) ** 2)
    fig.savefig(a.output, dpi=110)
    plt.close(fig)
    print("wrote", a.output)
