"""python3 -m mlsale_tools COMMAND ...: pictures and listings of mlsale HDF5 output
(docs/tools.md). Bad input (a missing file, an unknown field or series) is one line on stderr
and exit code 2, as the drivers do for bad parameters (docs/exit-codes.md)."""
import argparse
import importlib
import sys

from . import __version__
from .h5 import ToolError

# command -> module; each module has add_arguments(parser) and run(args)
COMMANDS = {
    "list": "listing",
    "plot-field": "field",
    "plot-series": "series",
    "plot-profile": "profile",
    "plot-cavity": "cavity",
    "plot-cylinder": "cylinder",
    "plot-steady": "steady",
}


def parser():
    ap = argparse.ArgumentParser(prog="mlsale_tools", description=__doc__)
    ap.add_argument("--version", action="version", version=f"mlsale_tools {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command, module in COMMANDS.items():
        m = importlib.import_module("." + module, __package__)
        doc = m.__doc__ or ""
        p = sub.add_parser(command, help=doc.strip().splitlines()[0], description=doc,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        m.add_arguments(p)
        p.set_defaults(run=m.run)
    return ap


def main(argv=None):
    a = parser().parse_args(argv)
    try:
        a.run(a)
    except ToolError as e:
        print(f"mlsale_tools {a.command}: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
