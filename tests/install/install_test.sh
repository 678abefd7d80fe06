#!/usr/bin/env bash
# The install test (CTest `install`, issue 22 item 1): stage `cmake --install` into a fresh
# prefix, then use it as a user would, with nothing from the source or build tree:
#   1. the layout: libraries, headers, drivers, case files, tools, CMake package, mlsale.pc;
#   2. no installed package file names the source or build tree;
#   3. an installed driver finds its case data under the prefix (cavity's reference_dir);
#   4. examples/custom_driver configures with -DCMAKE_PREFIX_PATH=<prefix>, builds, and its
#      driver passes --check;
#   5. pkg-config --cflags --libs mlsale alone compiles and links the same example (the whole
#      pipeline: every module library and dependency), and mlsale.pc, the CMake package and
#      core/version.hpp give one version.
# usage: install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" src="$2" work="$3"
prefix="$work/prefix"
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
echo "-- installed into $prefix ($(wc -l <"$work/install.log") lines of log)"

for f in lib/libmlsale_core.a lib/libmlsale_driver.a include/mlsale/semidiscrete/operator.hpp \
  include/mlsale/driver/flow_case.hpp include/mlsale/core/data_dir.hpp include/mlsale/core/version.hpp \
  bin/cavity bin/taylor_green \
  share/mlsale/cases/cavity/reference/ghia1982_u_vertical_centerline.csv \
  share/mlsale/cases/sod/ci.toml share/mlsale/tools/plot_profile.py \
  lib/cmake/mlsale/mlsaleConfig.cmake lib/cmake/mlsale/mlsaleConfigVersion.cmake \
  lib/cmake/mlsale/mlsaleTargets.cmake lib/pkgconfig/mlsale.pc; do
  [ -e "$prefix/$f" ] || fail "missing $f"
done
[ -x "$prefix/bin/cavity" ] || fail "bin/cavity is not executable"
echo "-- layout ok"

for tree in "$src" "$(cd "$build" && pwd)"; do
  if grep -rlF "$tree" "$prefix/lib/cmake" "$prefix/lib/pkgconfig"; then
    fail "the package files above name $tree"
  fi
done
echo "-- package files name neither the source nor the build tree"

ref=$("$prefix/bin/cavity" --help | grep -A1 "reference_dir" || true)
case "$ref" in
  *"$prefix/share/mlsale/cases/cavity/reference"*) echo "-- cavity: reference_dir in the prefix" ;;
  *) fail "installed cavity's reference_dir is not in the prefix: $ref" ;;
esac

cmake -S "$src/examples/custom_driver" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >"$work/example-configure.log" ||
  { cat "$work/example-configure.log"; fail "the example does not configure"; }
cmake --build "$work/example" -j 2 >"$work/example-build.log" 2>&1 ||
  { cat "$work/example-build.log"; fail "the example does not build"; }
(cd "$work" && OMP_NUM_THREADS=2 "$work/example/sine_flow" --check) ||
  fail "examples/custom_driver: sine_flow --check failed"
echo "-- examples/custom_driver: configured, built and checked against the prefix"

export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
flags=$(pkg-config --cflags --libs mlsale) || fail "pkg-config --cflags --libs mlsale"
echo "-- pkg-config: $flags"
# shellcheck disable=SC2086  # the flags are words
c++ -O1 "$src/examples/custom_driver/sine_flow.cpp" -o "$work/sine_flow_pc" $flags ||
  fail "examples/custom_driver/sine_flow.cpp does not build with pkg-config's flags"
"$work/sine_flow_pc" --help >"$work/sine_flow_pc.log" || fail "sine_flow (pkg-config) --help"
grep -q "usage: sine_flow" "$work/sine_flow_pc.log" || fail "sine_flow (pkg-config): no usage line"
pc_version=$(pkg-config --modversion mlsale)
cmake_version=$(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")$/\1/p' "$prefix/lib/cmake/mlsale/mlsaleConfigVersion.cmake")
hdr_version=$(sed -n 's/^#define MLSALE_VERSION "\(.*\)"$/\1/p' "$prefix/include/mlsale/core/version.hpp")
if [ -z "$pc_version" ] || [ "$pc_version" != "$cmake_version" ] || [ "$pc_version" != "$hdr_version" ]; then
  fail "versions differ: mlsale.pc '$pc_version', CMake package '$cmake_version', core/version.hpp '$hdr_version'"
fi
echo "-- pkg-config: built and ran the example; version $pc_version in mlsale.pc, the CMake package and core/version.hpp"
echo "install_test: ok"
