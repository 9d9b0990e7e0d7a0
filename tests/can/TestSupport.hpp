#pragma once
// Shared helpers of the CAN tests: a private temporary directory (waiting: Eventually.hpp).

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace dockpilot::can::test {

/// A fresh directory under /tmp (AF_UNIX paths must stay short), removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = "/tmp/dpcan.XXXXXX";
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace dockpilot::can::test
