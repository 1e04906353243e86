#include <cstdlib>
#include <string>
#include <system_error>

#include "geodata/geodata.hpp"

namespace plans::geodata {
namespace fs = std::filesystem;

namespace {

// The running program's directory (Linux: /proc/self/exe), empty if it cannot be read.
fs::path program_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : exe.parent_path();
}

std::vector<fs::path> candidate_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("PLANS_DATA_DIR"); env != nullptr && *env != '\0') {
    dirs.emplace_back(env);
  }
  if (const fs::path dir = program_dir(); !dir.empty()) {
    dirs.push_back(dir / "share/plans");
    dirs.push_back(dir.parent_path() / "share/plans");
  }
  dirs.emplace_back(PLANS_DATA_INSTALL_DIR);
  return dirs;
}

std::string list(const std::vector<fs::path>& dirs) {
  std::string out;
  for (const auto& d : dirs) out += (out.empty() ? "" : ", ") + d.string();
  return out;
}

}  // namespace

fs::path data_dir() {
  const auto dirs = candidate_dirs();
  for (const auto& d : dirs) {
    std::error_code ec;
    if (fs::is_directory(d / "geomag", ec)) return d;
  }
  throw DataError("PLANS data directory not found (looked for geomag/ in " + list(dirs) +
                  "); set PLANS_DATA_DIR to the directory holding geomag/ and dem/");
}

fs::path data_file(std::string_view relative) {
  const fs::path file = data_dir() / relative;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw DataError("data file " + file.string() + " is missing");
  }
  return file;
}

}  // namespace plans::geodata
