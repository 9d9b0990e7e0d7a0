#pragma once

#include <filesystem>

namespace dockpilot::io {

/// The directory holding DockPilot's data files, laid out as in the source tree (api/,
/// migrations/, data/, config/, web/dist/, tests/data/scenarios/standard/), so one relative path
/// names a file in a checkout and in an installed prefix alike. The first that applies:
///  1. $DOCKPILOT_DATA_DIR;
///  2. <directory of the executable>/../share/dockpilot, if it exists: an installed prefix
///     (`cmake --install`, the Debian package), found wherever the prefix was copied to;
///  3. the source tree of the build tree the executable sits in: the first directory above the
///     executable holding dockpilot-source-dir (CMake writes it into the build directory), which
///     names the checkout. Not compiled in, so installed binaries carry no source path;
///  4. the working directory.
std::filesystem::path data_dir();

/// `path` itself if it is absolute or exists relative to the working directory, else
/// data_dir() / path (whether or not that exists, so errors name where it was looked for last).
std::filesystem::path resolve_data_path(const std::filesystem::path& path);

}  // namespace dockpilot::io
