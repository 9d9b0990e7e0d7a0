#pragma once

#include <string>
#include <utility>
#include <vector>

namespace dockpilot::io {

/// Writes several files so that either all of them appear complete or none is touched: every
/// content goes to a temporary file beside its target (same directory, so rename is atomic),
/// is flushed and fsync'ed, and only then are the temporaries renamed onto the targets. On any
/// failure the temporaries are removed (and targets already renamed in this call are removed
/// too), and std::runtime_error names the path and the OS reason.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

/// write_files_atomically({{path, content}}).
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace dockpilot::io
