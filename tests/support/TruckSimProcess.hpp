#pragma once
// The real dockpilot-trucksim process for tests (tests/can and the daemon's integration tests):
// started on the AF_UNIX datagram transport in a directory of the test's own, driven through its
// fault-control socket, terminated and reaped on destruction.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace dockpilot::testsupport {

/// The whole content of a text file ("" when it cannot be read).
std::string slurp(const std::filesystem::path& path);

/// Runs `args` (args[0] the executable) to its end with stdout and stderr in `out_path`; returns
/// its exit code, -signal when a signal ended it, -1000 when it could not be started.
int run_to_end(const std::vector<std::string>& args, const std::filesystem::path& out_path);

/// dockpilot-trucksim (the DOCKPILOT_TRUCKSIM this library was built with) on the datagram
/// transport: its bus socket is dir/truck.sock, the daemon's (peer) socket dir/daemon.sock, its
/// fault-control socket dir/truck.ctl; stdout and stderr go to dir/trucksim.log. `extra_args` are
/// appended to the command line (--plant, --initial-state, --candump, ...).
class TruckSimProcess {
 public:
  TruckSimProcess(const std::filesystem::path& dir, const std::vector<std::string>& extra_args);
  ~TruckSimProcess();
  TruckSimProcess(const TruckSimProcess&) = delete;
  TruckSimProcess& operator=(const TruckSimProcess&) = delete;

  static std::filesystem::path bus_socket(const std::filesystem::path& dir) {
    return dir / "truck.sock";
  }
  static std::filesystem::path peer_socket(const std::filesystem::path& dir) {
    return dir / "daemon.sock";
  }
  static std::filesystem::path control_socket(const std::filesystem::path& dir) {
    return dir / "truck.ctl";
  }

  /// Started (the spawn succeeded) and not yet stopped.
  bool running() const { return pid_ > 0; }
  /// SIGTERM, up to 5 s for it to exit, then SIGKILL; returns its exit code (-1 when it had to be
  /// killed or died of a signal). Idempotent.
  int stop();
  /// Sends "KIND on|off|SECONDS" to the fault-control socket; returns the reply ("ok",
  /// "error: ...") or "(no reply)" after 2 s.
  std::string control(const std::string& text) const;
  /// What the process wrote to stdout and stderr so far.
  std::string log() const;

 private:
  std::filesystem::path dir_;
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

}  // namespace dockpilot::testsupport
