#include "io/DataDir.hpp"

#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

namespace dockpilot::io {

namespace fs = std::filesystem;

namespace {

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

fs::path source_dir_of_build_tree(const fs::path& exe_dir) {
  for (fs::path dir = exe_dir; !dir.empty(); dir = dir.parent_path()) {
    std::ifstream marker(dir / "dockpilot-source-dir");
    std::string source;
    if (marker && std::getline(marker, source) && !source.empty()) return source;
    if (dir == dir.root_path()) break;
  }
  return {};
}

}  // namespace

fs::path data_dir() {
  if (const char* env = std::getenv("DOCKPILOT_DATA_DIR"); env && *env) return env;
  const fs::path exe_dir = executable_dir();
  if (!exe_dir.empty()) {
    std::error_code ec;
    const fs::path installed = exe_dir.parent_path() / "share" / "dockpilot";
    if (fs::is_directory(installed, ec)) return installed;
    if (fs::path source = source_dir_of_build_tree(exe_dir); !source.empty()) return source;
  }
  return fs::current_path();
}

fs::path resolve_data_path(const fs::path& path) {
  std::error_code ec;
  if (path.is_absolute() || fs::exists(path, ec)) return path;
  return data_dir() / path;
}

}  // namespace dockpilot::io
