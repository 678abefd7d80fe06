"""What a run's file holds: attributes, snapshots (time, particles), the fields of the last
snapshot, the series (rows, columns) and the summary (key = value).

    python3 -m mlsale_tools list out/sod.h5
"""
from .h5 import columns, complete_snapshots, open_file


def add_arguments(ap):
    ap.add_argument("file")


def short(v):
    if isinstance(v, bytes):
        v = v.decode()
    if isinstance(v, str):
        first = v.strip().splitlines()[0] if v.strip() else ""
        return repr(first + (" ..." if "\n" in v.strip() else ""))
    try:
        return f"{float(v):.10g}"
    except (TypeError, ValueError):
        return str(v)


def run(a):
    with open_file(a.file) as f:
        print(f"file {a.file}: case {short(f.attrs.get('case', ''))}, dim {f.attrs.get('dim', '?')}, "
              f"version {short(f.attrs.get('version', ''))}")
        names = complete_snapshots(f)
        print(f"snapshots ({len(names)} complete):")
        for k, n in enumerate(names):
            g = f["snapshots"][n]
            npart = g["position"].shape[0] if "position" in g else "?"
            print(f"  {k:4d}  {n}  time {float(g.attrs['time']):.6g}  particles {npart}")
        if names:
            g = f["snapshots"][names[-1]]
            print("fields:")
            for name in sorted(g):
                d = g[name]
                print(f"  {name}  {d.dtype}  {'x'.join(str(s) for s in d.shape)}")
        print("series:")
        for name in sorted(f["series"]) if "series" in f else []:
            d = f["series"][name]
            print(f"  {name}  {d.shape[0]} rows  columns: {' '.join(columns(d))}")
        print("summary:")
        s = f["summary"].attrs if "summary" in f else {}
        for key in sorted(s):
            print(f"  {key} = {short(s[key])}")
