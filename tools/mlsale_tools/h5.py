"""Reading mlsale HDF5 files (layout: docs/output.md) with errors a user can act on."""
import os

import numpy as np


class ToolError(Exception):
    """Bad input named in one line; the command line turns it into exit code 2."""


def open_file(path):
    import h5py

    if not os.path.exists(path):
        raise ToolError(f"file '{path}' does not exist")
    try:
        # locking=False: a run that is still writing keeps the file open (docs/output.md).
        return h5py.File(path, "r", locking=False)
    except (OSError, TypeError):
        try:
            return h5py.File(path, "r")
        except OSError as e:
            raise ToolError(f"file '{path}' is not an HDF5 file ({e})") from None


def complete_snapshots(f):
    """Names of the snapshots whose @complete marker is 1, in order (unfinished ones skipped)."""
    if "snapshots" not in f:
        return []
    return sorted(k for k in f["snapshots"] if f["snapshots"][k].attrs.get("complete", 0) == 1)


def snapshot(f, index, path=""):
    names = complete_snapshots(f)
    if not names:
        raise ToolError(f"file '{path}' has no complete snapshot")
    if not -len(names) <= index < len(names):
        raise ToolError(f"snapshot {index} not in '{path}' (it has {len(names)}: 0..{len(names) - 1})")
    return f["snapshots"][names[index]]


def series_names(f):
    return sorted(f["series"]) if "series" in f else []


def columns(d):
    cols = d.attrs.get("columns")
    if cols is None:
        return [f"column_{k}" for k in range(d.shape[1] if d.ndim == 2 else 1)]
    return [c.decode() if isinstance(c, bytes) else str(c) for c in cols]


def series(f, name, path=""):
    names = series_names(f)
    if name not in names:
        raise ToolError(f"unknown series '{name}' in '{path}' (series: {', '.join(names) or 'none'})")
    d = f["series"][name]
    return columns(d), np.atleast_2d(np.asarray(d[...], dtype=float).reshape(d.shape[0], -1))
