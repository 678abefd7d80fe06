#pragma once
// Scratch directory for a test file: $MLSALE_TEST_TMP (set by CTest) or the system temporary
// directory, then `sub`; created if missing.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace mlsale::testing {

inline std::filesystem::path test_tmp_dir(const std::string& sub = "") {
  const char* env = std::getenv("MLSALE_TEST_TMP");
  std::filesystem::path dir =
      env ? std::filesystem::path(env) : std::filesystem::temp_directory_path() / "mlsale_test";
  if (!sub.empty()) dir /= sub;
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mlsale::testing
