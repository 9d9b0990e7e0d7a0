#include "TruckSimProcess.hpp"

#include "Eventually.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace dockpilot::testsupport {

namespace {

// posix_spawn (not fork): the test processes run threads (io contexts, daemons' pipes).
pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& out_path) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int exit_code(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run_to_end(const std::vector<std::string>& args, const std::filesystem::path& out_path) {
  const pid_t pid = spawn(args, out_path);
  if (pid <= 0) return -1000;
  int status = 0;
  ::waitpid(pid, &status, 0);
  return exit_code(status);
}

TruckSimProcess::TruckSimProcess(const std::filesystem::path& dir,
                                 const std::vector<std::string>& extra_args)
    : dir_(dir) {
  std::vector<std::string> args{DOCKPILOT_TRUCKSIM,
                                "--transport",
                                "datagram",
                                "--bus-socket",
                                bus_socket(dir).string(),
                                "--peer-socket",
                                peer_socket(dir).string(),
                                "--control-socket",
                                control_socket(dir).string()};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  pid_ = spawn(args, dir / "trucksim.log");
}

TruckSimProcess::~TruckSimProcess() {
  stop();
}

int TruckSimProcess::stop() {
  using namespace std::chrono_literals;
  if (pid_ <= 0) return exit_code_;
  ::kill(pid_, SIGTERM);
  int status = 0;
  if (dockpilot::test::eventually([&] { return ::waitpid(pid_, &status, WNOHANG) == pid_; }, 5s)) {
    pid_ = -1;
    return exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  return exit_code_ = -1;
}

std::string TruckSimProcess::control(const std::string& text) const {
  const int s = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s < 0) return "(no socket)";
  sockaddr_un me{}, to{};
  me.sun_family = to.sun_family = AF_UNIX;
  const std::string mine = (dir_ / "ctl-client").string();
  const std::string theirs = control_socket(dir_).string();
  ::unlink(mine.c_str());
  std::strncpy(me.sun_path, mine.c_str(), sizeof me.sun_path - 1);
  std::strncpy(to.sun_path, theirs.c_str(), sizeof to.sun_path - 1);
  ::bind(s, reinterpret_cast<sockaddr*>(&me), sizeof me);
  timeval tv{2, 0};
  ::setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::sendto(s, text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  char buf[256];
  const ssize_t n = ::recv(s, buf, sizeof buf, 0);
  ::close(s);
  ::unlink(mine.c_str());
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "(no reply)";
}

std::string TruckSimProcess::log() const {
  return slurp(dir_ / "trucksim.log");
}

}  // namespace dockpilot::testsupport
