#include "can/CanTransport.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include <boost/asio/error.hpp>

namespace dockpilot::can {

namespace {

using OpenResult = CanResult<std::unique_ptr<CanTransport>>;

std::string errno_text(int e) {
  return std::strerror(e);
}

bool make_unix_address(const std::string& path, sockaddr_un& addr) {
  std::memset(&addr, 0, sizeof addr);
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path) return false;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return true;
}

// Removes a socket file that no live endpoint owns; refuses one that is in use.
CanResult<std::monostate> clear_stale_socket(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) return CanResult<std::monostate>::success({});
  if (!S_ISSOCK(st.st_mode)) {
    return CanResult<std::monostate>::failure(
        CanStatus::SystemError, "datagram local_path '" + path + "': exists and is not a socket");
  }
  const int probe = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr;
  make_unix_address(path, addr);
  const bool alive =
      probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  if (probe >= 0) ::close(probe);
  if (alive) {
    return CanResult<std::monostate>::failure(
        CanStatus::SystemError, "datagram local_path '" + path + "': in use by another endpoint");
  }
  ::unlink(path.c_str());
  return CanResult<std::monostate>::success({});
}

}  // namespace

CanResult<TransportType> parse_transport_type(std::string_view s) {
  if (s == "socketcan") return CanResult<TransportType>::success(TransportType::SocketCan);
  if (s == "datagram") return CanResult<TransportType>::success(TransportType::Datagram);
  return CanResult<TransportType>::failure(
      CanStatus::BadFormat, "transport '" + std::string(s) + "': must be socketcan or datagram");
}

CanResult<std::unique_ptr<CanTransport>> CanTransport::open(boost::asio::io_context& io,
                                                            const TransportConfig& config) {
  if (config.type == TransportType::SocketCan) {
    const std::string who = "socketcan interface '" + config.interface + "': ";
    if (config.interface.empty() || config.interface.size() >= IFNAMSIZ) {
      return OpenResult::failure(
          CanStatus::BadFormat,
          who + "name must be 1.." + std::to_string(IFNAMSIZ - 1) + " characters");
    }
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
      const int e = errno;
      return OpenResult::failure(
          CanStatus::SystemError,
          who + "socket(PF_CAN, SOCK_RAW, CAN_RAW): " + errno_text(e) +
              (e == EAFNOSUPPORT ? " (this kernel has no SocketCAN support; use the datagram "
                                   "transport)"
                                 : ""));
    }
    auto fail = [&](const std::string& what) {
      const int e = errno;
      ::close(fd);
      return OpenResult::failure(CanStatus::SystemError, who + what + ": " + errno_text(e));
    };
    ifreq ifr;
    std::memset(&ifr, 0, sizeof ifr);
    std::memcpy(ifr.ifr_name, config.interface.c_str(), config.interface.size());
    if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail("ioctl(SIOCGIFINDEX)");
    // Every error class, so that bus-off, error-passive and restarts reach the event handler.
    const can_err_mask_t err_mask = CAN_ERR_MASK;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) {
      return fail("setsockopt(CAN_RAW_ERR_FILTER)");
    }
    sockaddr_can addr;
    std::memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail("bind");
    return OpenResult::success(std::unique_ptr<CanTransport>(new CanTransport(io, fd, config)));
  }

  // Datagram transport.
  sockaddr_un local, peer;
  if (!make_unix_address(config.local_path, local)) {
    return OpenResult::failure(CanStatus::BadFormat, "datagram local_path '" + config.local_path +
                                                         "': must be 1..107 bytes");
  }
  if (!make_unix_address(config.peer_path, peer)) {
    return OpenResult::failure(CanStatus::BadFormat, "datagram peer_path '" + config.peer_path +
                                                         "': must be 1..107 bytes");
  }
  if (config.local_path == config.peer_path) {
    return OpenResult::failure(CanStatus::BadFormat,
                               "datagram peer_path: must differ from local_path");
  }
  if (auto r = clear_stale_socket(config.local_path); !r.ok()) {
    return OpenResult::failure(r.status, r.error);
  }
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return OpenResult::failure(CanStatus::SystemError,
                               "datagram local_path '" + config.local_path +
                                   "': socket(AF_UNIX, SOCK_DGRAM): " + errno_text(errno));
  }
  if (::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) < 0) {
    const int e = errno;
    ::close(fd);
    return OpenResult::failure(CanStatus::SystemError, "datagram local_path '" + config.local_path +
                                                           "': bind: " + errno_text(e));
  }
  auto t = std::unique_ptr<CanTransport>(new CanTransport(io, fd, config));
  t->try_connect();  // the peer may not be bound yet; send() retries
  return OpenResult::success(std::move(t));
}

CanTransport::CanTransport(boost::asio::io_context& io, int fd, TransportConfig config)
    : config_(std::move(config)), descriptor_(io, fd), fd_(fd) {}

CanTransport::~CanTransport() {
  boost::system::error_code ec;
  descriptor_.cancel(ec);
  descriptor_.close(ec);
  if (config_.type == TransportType::Datagram) ::unlink(config_.local_path.c_str());
}

bool CanTransport::try_connect() {
  sockaddr_un peer;
  make_unix_address(config_.peer_path, peer);
  const bool ok = ::connect(fd_, reinterpret_cast<sockaddr*>(&peer), sizeof peer) == 0;
  connected_.store(ok);
  return ok;
}

void CanTransport::start(FrameHandler on_frame, EventHandler on_event) {
  on_frame_ = std::move(on_frame);
  on_event_ = std::move(on_event);
  running_ = true;
  wait_readable();
}

void CanTransport::stop() {
  running_ = false;
  boost::system::error_code ec;
  descriptor_.cancel(ec);
}

void CanTransport::wait_readable() {
  descriptor_.async_wait(
      boost::asio::posix::descriptor_base::wait_read,
      [this, life = std::weak_ptr<int>(life_)](const boost::system::error_code& ec) {
        if (ec || life.expired() || !running_) return;
        drain();
        if (running_) wait_readable();
      });
}

// The shared read path: every readable wake-up drains all queued units.
void CanTransport::drain() {
  std::array<std::uint8_t, 128> buf;  // larger than CANFD_MTU, so oversize units are detected
  for (;;) {
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
      if (errno == ECONNREFUSED) {  // datagram: the connected peer went away; not fatal
        connected_ = false;
        continue;
      }
      ++rx_errors_;
      BusEvent e;
      e.text = "recv: " + errno_text(errno);
      if (on_event_) on_event_(e);
      return;
    }
    const auto size = static_cast<std::size_t>(n);
    auto w = from_wire(std::span<const std::uint8_t>(buf.data(), std::min(size, buf.size())));
    if (size > buf.size()) w = CanResult<WireFrame>::failure(CanStatus::BadFormat, "oversize unit");
    const auto now = unix_time_us();
    if (!w.ok()) {
      ++rx_errors_;
      BusEvent e;
      e.text = w.error;
      if (on_event_) on_event_(e);
      continue;
    }
    if (w.value.is_error) {
      ++rx_errors_;
      auto& e = w.value.event;
      if (e.bus_off) bus_off_ = true;
      if (e.restarted) bus_off_ = false;
      if (auto log = std::atomic_load(&log_)) {
        CandumpRecord r;
        r.time_us = now;
        r.interface = config_.interface;
        r.error_frame = true;
        r.frame.id = e.error_class;
        r.frame.dlc = 8;
        r.frame.data = e.data;
        log->write(r);
      }
      if (on_event_) on_event_(e);
      continue;
    }
    ++rx_frames_;
    if (auto log = std::atomic_load(&log_)) log->write(now, config_.interface, w.value.frame);
    if (on_frame_) on_frame_(w.value.frame);
  }
}

CanResult<std::monostate> CanTransport::send(const CanFrame& frame) {
  const auto bytes = to_wire(frame);
  auto r = send_wire(bytes);
  if (r.ok()) {
    if (auto log = std::atomic_load(&log_)) log->write(unix_time_us(), config_.interface, frame);
  }
  return r;
}

// The shared write path.
CanResult<std::monostate> CanTransport::send_wire(std::span<const std::uint8_t> bytes) {
  using R = CanResult<std::monostate>;
  const bool datagram = config_.type == TransportType::Datagram;
  if (datagram && !connected_ && !try_connect()) {
    ++tx_dropped_;
    return R::failure(CanStatus::PeerAbsent,
                      "datagram peer_path '" + config_.peer_path + "': not bound");
  }
  const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(bytes.size())) {
    ++tx_frames_;
    return R::success({});
  }
  const int e = n < 0 ? errno : EMSGSIZE;
  ++tx_dropped_;
  if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) {
    return R::failure(CanStatus::WouldBlock, config_.interface + ": transmit queue full");
  }
  if (datagram && (e == ECONNREFUSED || e == ENOTCONN || e == ENOENT)) {
    connected_ = false;  // the peer restarted or left; reconnect on the next send
    return R::failure(CanStatus::PeerAbsent,
                      "datagram peer_path '" + config_.peer_path + "': " + errno_text(e));
  }
  return R::failure(CanStatus::SystemError,
                    (datagram ? "datagram peer_path '" + config_.peer_path
                              : "socketcan interface '" + config_.interface) +
                        "': send: " + errno_text(e));
}

void CanTransport::set_log(std::shared_ptr<CandumpWriter> log) {
  std::atomic_store(&log_, log);
}

CanTransport::Stats CanTransport::stats() const {
  return Stats{rx_frames_.load(), rx_errors_.load(), tx_frames_.load(), tx_dropped_.load()};
}

}  // namespace dockpilot::can
