#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "daemon/HttpTypes.hpp"

namespace dockpilot::server {

/// The browser HMI's files (the Vite build in web/dist) served on the API's origin. A plain
/// function Request -> Response like the router: GET/HEAD of a path outside /api/ maps to a file
/// under the web root ("/" and "/dir/" to index.html). Paths with "..", backslashes or NUL, and
/// anything that resolves (through symlinks) outside the root, are refused as not found, never
/// read. Caching: Vite's content-hashed /assets/ files are immutable for a year; everything else
/// (index.html first) is revalidated on each load with an ETag (size + mtime), so a rebuilt HMI
/// is picked up without stale script references.
class StaticFiles {
 public:
  /// `root` may not exist yet (HMI not built): requests then get a 404 that says how to build it.
  explicit StaticFiles(std::filesystem::path root);

  /// The file response, 304 when `if_none_match` matches, a 404 response for a missing file
  /// under the root, or nullopt when the request is not for static files (API paths, other
  /// methods), so the caller answers with its own JSON 404.
  std::optional<Response> serve(const Request& req) const;

  /// Content type by file extension (".js" -> "text/javascript; charset=utf-8", ...).
  static std::string content_type(const std::string& extension);

  const std::filesystem::path& root() const { return root_; }

 private:
  std::filesystem::path root_;
};

}  // namespace dockpilot::server
