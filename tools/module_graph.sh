#!/usr/bin/env bash
# Redraws docs/modules.svg from the module graph the build writes (build/modules.dot, made by
# lib/CMakeLists.txt at configure time) and refreshes the committed copy docs/modules.dot, which
# the CTest test module_graph compares with the build's. Needs Graphviz (apt-get install graphviz).
#   tools/module_graph.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
cp "$build/modules.dot" "$here/docs/modules.dot"
dot -Tsvg "$here/docs/modules.dot" -o "$here/docs/modules.svg"
echo "wrote docs/modules.dot and docs/modules.svg"
