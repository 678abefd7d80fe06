#include "core/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace mlsale {

namespace {

// The running program's folder, from /proc/self/exe (Linux); empty when it cannot be read.
std::filesystem::path program_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

bool has_cases(const std::filesystem::path& dir) {
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_directory(dir / "cases", ec);
}

}  // namespace

std::string data_dir() {
  if (const char* env = std::getenv("MLSALE_DATA_DIR"); env && *env) return env;
  const std::filesystem::path bin = program_dir();
  if (!bin.empty()) {
    const std::filesystem::path installed = (bin / MLSALE_BIN_TO_DATA).lexically_normal();
    if (has_cases(installed)) return installed.string();
  }
  return MLSALE_SOURCE_DIR;
}

}  // namespace mlsale
