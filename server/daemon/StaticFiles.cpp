#include "daemon/StaticFiles.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

namespace dockpilot::server {

namespace fs = std::filesystem;

StaticFiles::StaticFiles(fs::path root) : root_(fs::weakly_canonical(root)) {}

std::string StaticFiles::content_type(const std::string& extension) {
  static const std::map<std::string, std::string> types{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".ico", "image/x-icon"},
      {".webmanifest", "application/manifest+json"},
      {".woff2", "font/woff2"},
      {".txt", "text/plain; charset=utf-8"},
      {".yaml", "application/yaml"},
  };
  std::string ext = extension;
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  auto it = types.find(ext);
  return it == types.end() ? "application/octet-stream" : it->second;
}

static Response not_found(const std::string& message) {
  Response r;
  r.status = 404;
  r.content_type = "text/plain; charset=utf-8";
  r.body = message + "\n";
  r.headers.emplace_back("Cache-Control", "no-store");
  return r;
}

std::optional<Response> StaticFiles::serve(const Request& req) const {
  if (req.method != "GET" && req.method != "HEAD") return std::nullopt;
  const std::string& path = req.path;
  // API paths keep the API's JSON errors.
  if (path.empty() || path[0] != '/' || path == "/api" || path.rfind("/api/", 0) == 0 ||
      path == "/metrics")
    return std::nullopt;
  if (path.find('\\') != std::string::npos || path.find('\0') != std::string::npos)
    return not_found("not found: " + path);
  std::string rel = path.substr(1);
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  fs::path relative(rel);
  for (const auto& part : relative)
    if (part == "..") return not_found("not found: " + path);

  std::error_code ec;
  if (!fs::is_directory(root_, ec))
    return not_found("the HMI is not built (no " + root_.string() +
                     "); run ./tools/build.sh, or set paths/web in the configuration");
  const fs::path file = fs::weakly_canonical(root_ / relative, ec);
  // Symlinks may not lead out of the root.
  auto [root_end, file_it] = std::mismatch(root_.begin(), root_.end(), file.begin(), file.end());
  (void)file_it;
  if (ec || root_end != root_.end() || !fs::is_regular_file(file, ec))
    return not_found("not found: " + path);

  const auto size = fs::file_size(file, ec);
  const auto mtime = fs::last_write_time(file, ec);
  if (ec) return not_found("not found: " + path);
  std::ostringstream tag;
  tag << '"' << std::hex << size << '-'
      << static_cast<unsigned long long>(mtime.time_since_epoch().count()) << '"';

  Response r;
  r.content_type = content_type(file.extension().string());
  const bool hashed = rel.rfind("assets/", 0) == 0;
  r.headers.emplace_back("Cache-Control",
                         hashed ? "public, max-age=31536000, immutable" : "no-cache");
  r.headers.emplace_back("ETag", tag.str());
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  if (!req.if_none_match.empty() && req.if_none_match == tag.str()) {
    r.status = 304;
    return r;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) return not_found("not found: " + path);
  std::ostringstream body;
  body << in.rdbuf();
  r.body = body.str();
  return r;
}

}  // namespace dockpilot::server
