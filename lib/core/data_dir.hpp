#pragma once
#include <string>

namespace mlsale {

// The folder that holds mlsale's data: cases/ (case files, reference tables) and tools/.
// In order:
//   1. $MLSALE_DATA_DIR, when set and not empty;
//   2. <dir of the running program>/../share/mlsale, when it has cases/ (an installed driver,
//      <prefix>/bin/x -> <prefix>/share/mlsale; docs/install.md);
//   3. the source tree the library was built from (drivers run from a build tree).
// Installed code thus does not depend on the source tree; 3 is a fallback only.
std::string data_dir();

}  // namespace mlsale
