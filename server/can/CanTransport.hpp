#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <variant>

#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>

#include "can/CanFrame.hpp"
#include "can/CanWire.hpp"
#include "can/CandumpLog.hpp"

namespace dockpilot::can {

enum class TransportType {
  SocketCan,  ///< PF_CAN raw socket bound to a named interface (vcan0, can0)
  Datagram,   ///< the same struct can_frame bytes over an AF_UNIX datagram socket pair of paths
};

/// Which bus to open. Validation of the fields happens in CanTransport::open().
struct TransportConfig {
  TransportType type = TransportType::Datagram;
  /// SocketCAN: the interface to bind. Datagram: only the name written into the candump log.
  std::string interface = "vcan0";
  std::string local_path;  ///< Datagram: AF_UNIX path this endpoint binds (unlinked on close)
  std::string peer_path;   ///< Datagram: AF_UNIX path of the other endpoint
};

/// Parses "socketcan" / "datagram"; nullopt-like failure with BadFormat otherwise.
CanResult<TransportType> parse_transport_type(std::string_view s);

/// A CAN bus endpoint on an Asio io_context. Both transports share one read path (non-blocking
/// recv of whole `struct can_frame` units, woken by the descriptor's async_wait) and one write
/// path (a non-blocking send of the 16 bytes); only opening differs.
///
/// Reception runs on the io_context's thread(s); send() may be called from any thread (one
/// non-blocking system call, never waits). Error frames (SocketCAN with CAN_RAW_ERR_FILTER, or
/// error frames arriving over the datagram transport) reach the event handler; bus-off is latched
/// in bus_off() until a "controller restarted" error frame.
class CanTransport {
 public:
  using FrameHandler = std::function<void(const CanFrame&)>;
  using EventHandler = std::function<void(const BusEvent&)>;

  struct Stats {
    std::uint64_t rx_frames = 0;
    std::uint64_t rx_errors = 0;  ///< error frames and malformed units
    std::uint64_t tx_frames = 0;
    std::uint64_t tx_dropped = 0;  ///< would block or peer absent
  };

  /// Opens the bus. Failure (status SystemError / BadFormat) carries a message naming the
  /// interface or path and the errno text, e.g. "socketcan interface 'vcan0': socket(PF_CAN,
  /// SOCK_RAW, CAN_RAW): Address family not supported by protocol".
  static CanResult<std::unique_ptr<CanTransport>> open(boost::asio::io_context& io,
                                                       const TransportConfig& config);

  ~CanTransport();
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  /// Starts asynchronous reception; handlers run on the io_context.
  void start(FrameHandler on_frame, EventHandler on_event = {});
  /// Cancels reception (call on the io_context's thread or after it stopped).
  void stop();

  /// Sends one frame without blocking. WouldBlock when the queue is full, PeerAbsent when the
  /// datagram peer is not bound (both counted in tx_dropped), SystemError otherwise.
  CanResult<std::monostate> send(const CanFrame& frame);
  /// Sends raw wire bytes (tests and fault injection: error frames, malformed units).
  CanResult<std::monostate> send_wire(std::span<const std::uint8_t> bytes);

  /// Logs every frame sent and received (candump format) to this writer; nullptr stops logging.
  void set_log(std::shared_ptr<CandumpWriter> log);

  bool bus_off() const { return bus_off_.load(); }
  Stats stats() const;
  const TransportConfig& config() const { return config_; }

 private:
  CanTransport(boost::asio::io_context& io, int fd, TransportConfig config);
  void wait_readable();
  void drain();
  bool try_connect();  // datagram: connect to the peer (lets the kernel skip the queue limit)

  TransportConfig config_;
  boost::asio::posix::stream_descriptor descriptor_;
  int fd_;
  FrameHandler on_frame_;
  EventHandler on_event_;
  std::atomic<bool> connected_{false};
  std::atomic<bool> bus_off_{false};
  std::atomic<bool> running_{false};
  std::shared_ptr<CandumpWriter> log_;
  std::shared_ptr<int> life_ = std::make_shared<int>(0);  // guards queued handlers
  std::atomic<std::uint64_t> rx_frames_{0}, rx_errors_{0}, tx_frames_{0}, tx_dropped_{0};
};

}  // namespace dockpilot::can
