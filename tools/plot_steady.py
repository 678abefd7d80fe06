#!/usr/bin/python3
"""Kept for docs and bench/ scripts: the same as `python3 -m mlsale_tools plot-steady`
(tools/mlsale_tools/steady.py; docs/tools.md)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mlsale_tools.__main__ import main  # noqa: E402

sys.exit(main(["plot-steady"] + sys.argv[1:]))
