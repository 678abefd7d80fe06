"""mlsale_tools: pictures and listings of mlsale HDF5 output (docs/output.md, docs/tools.md).

    python3 -m mlsale_tools list out/sod.h5
    python3 -m mlsale_tools plot-field out/shear_wave.h5 --field speed -o field.png
"""

# Equal to project(VERSION) in the top CMakeLists.txt; the tools test (tests/tools.cmake)
# fails when the two differ.
__version__ = "0.1.0"
