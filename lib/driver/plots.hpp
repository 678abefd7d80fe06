#pragma once
// --plot (issue 22, item 3): pictures of a finished run, drawn by the Python tools
// (tools/mlsale_tools, docs/tools.md) from the run's HDF5 file, so that the C++ side needs no
// plotting library: <out>/<driver>_field.png (the last snapshot coloured by a field) and
// <out>/<driver>_series.png (every stored series), when the run has any.
#include <string>
#include <vector>

#include "driver/driver.hpp"

namespace mlsale {

// The interpreter: $MLSALE_PYTHON, else /usr/bin/python3 when it exists (Debian's, which has
// h5py and matplotlib from ./mlsale setup), else python3 on PATH.
std::string plot_python();

// Draws the pictures of ctx's output file; field as plot-field takes it (speed, density, ...).
// The tools print a `wrote PNG` line each. Returns the PNGs written. Throws IoError naming the
// command when one fails.
std::vector<std::string> plot_run(const DriverContext& ctx, const std::string& field);

}  // namespace mlsale
