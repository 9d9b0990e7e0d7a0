#include "io/AtomicFile.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace dockpilot::io {

namespace {

std::string os_error(const std::string& what, const std::string& path) {
  return what + " '" + path + "': " + std::strerror(errno);
}

/// Creates a unique temporary beside `target` and writes `content` to it; returns its name.
std::string write_temp(const std::string& target, const std::string& content) {
  std::string tmpl = target + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw std::runtime_error(os_error("cannot create a temporary file for", target));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string msg = os_error("cannot write", tmpl);
      ::close(fd);
      ::unlink(tmpl.c_str());
      throw std::runtime_error(msg);
    }
    done += static_cast<std::size_t>(n);
  }
  // mkstemp creates 0600; outputs are ordinary files.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0 || ::fsync(fd) != 0) {
    const std::string msg = os_error("cannot flush", tmpl);
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw std::runtime_error(msg);
  }
  if (::close(fd) != 0) {
    const std::string msg = os_error("cannot close", tmpl);
    ::unlink(tmpl.c_str());
    throw std::runtime_error(msg);
  }
  return tmpl;
}

}  // namespace

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temps;
  try {
    for (const auto& [path, content] : files) temps.push_back(write_temp(path, content));
  } catch (...) {
    for (const auto& t : temps) ::unlink(t.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (::rename(temps[i].c_str(), files[i].first.c_str()) != 0) {
      const std::string msg = os_error("cannot rename onto", files[i].first);
      for (std::size_t k = i; k < temps.size(); ++k) ::unlink(temps[k].c_str());
      for (std::size_t k = 0; k < i; ++k) ::unlink(files[k].first.c_str());
      throw std::runtime_error(msg);
    }
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_files_atomically({{path, content}});
}

}  // namespace dockpilot::io
