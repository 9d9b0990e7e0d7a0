// dockpilot-trucksim: the truck on the bus. Reads DockPilot's command frames, integrates the plant
// model at 100 Hz on a steady clock, sends feedback and localisation frames, honours the heartbeat
// and injects faults on command. See --help.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/local/datagram_protocol.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include "TruckSim.hpp"
#include "can/CanTransport.hpp"
#include "can/RealtimeThread.hpp"

namespace {

using namespace dockpilot;
namespace asio = boost::asio;

const char* kUsage = R"(usage: dockpilot-trucksim [options]
  --transport datagram|socketcan   bus transport (default datagram)
  --bus-socket PATH                datagram: this truck's AF_UNIX socket (required for datagram)
  --peer-socket PATH               datagram: the daemon's socket (default PATH.peer)
  --interface NAME                 socketcan interface (default vcan0; also the candump name)
  --initial-state beta,delta,x,y   start configuration P (trailer axle form, chapter 3) [rad,rad,m,m]
  --initial-steering A             start road-wheel angle [rad] (default 0)
  --vehicle K=V,...                VehicleParams: L1, L2, H [m], alpha_max [rad],
                                   alpha_rate_max [rad/s], gamma_max [rad] (defaults Table 5.1)
  --plant lagged|K=V,...           PlantOptions: steering_lag_tau, dead_time [s],
                                   pose_noise_std [m], heading_noise_std [rad],
                                   understeer_gradient [s^2/m], wheel_slip [-] (slip)
  --seed N                         seed of the measurement noise (default 1)
  --heartbeat-timeout S            brake when no heartbeat for longer (default 0.1 s)
  --command-timeout S              brake when no command for longer (default 0.1 s)
  --safety-decel A                 safety-layer deceleration (default 3.0 m/s^2)
  --fault KIND@START[+DURATION]    schedule a fault [s of simulated time]; KIND: drop-feedback,
                                   freeze-pose, corrupt-checksum, driver-override (repeatable)
  --control-socket PATH            AF_UNIX datagram socket taking "KIND on|off|SECONDS"
  --candump PATH                   log every frame sent and received (candump -l format)
  --duration S                     exit after S seconds (default: run until SIGINT/SIGTERM)
  --realtime-priority N            SCHED_FIFO priority 1..99 of the 100 Hz loop (default 0: normal
                                   scheduling) and memory locked in RAM (mlockall); keeps
                                   the period on a loaded machine
)";

struct Options {
  can::TransportConfig transport;
  bool interface_given = false;
  TrailerAxleState initial;
  double initial_steering = 0.0;
  VehicleParams vehicle;
  PlantOptions plant;
  TruckSimParams sim;
  struct FaultSpec {
    TruckFault fault;
    double start, end;
  };
  std::vector<FaultSpec> faults;
  std::string control_socket;
  std::string candump;
  double duration = std::numeric_limits<double>::infinity();
  int realtime_priority = 0;
};

struct UsageError {
  std::string what;
};

double number(const std::string& field, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw UsageError{field + ": '" + text + "' is not a number"};
  }
  if (used != text.size() || !std::isfinite(v)) {
    throw UsageError{field + ": '" + text + "' is not a finite number"};
  }
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::map<std::string, double> key_values(const std::string& flag, const std::string& text,
                                         const std::vector<std::string>& allowed) {
  std::map<std::string, double> kv;
  for (const auto& item : split(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw UsageError{flag + ": expected KEY=VALUE, got '" + item + "'"};
    const std::string key = item.substr(0, eq);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw UsageError{flag + " " + key + ": unknown key"};
    }
    kv[key] = number(flag + " " + key, item.substr(eq + 1));
  }
  return kv;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw UsageError{what};
}

Options parse(int argc, char** argv) {
  Options o;
  o.transport.interface = "vcan0";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) throw UsageError{a + ": missing value (or unknown option)"};
    const std::string v = argv[++i];
    if (a == "--transport") {
      auto t = can::parse_transport_type(v);
      if (!t.ok()) throw UsageError{"--" + t.error};
      o.transport.type = t.value;
    } else if (a == "--bus-socket") {
      o.transport.local_path = v;
    } else if (a == "--peer-socket") {
      o.transport.peer_path = v;
    } else if (a == "--interface") {
      o.transport.interface = v;
      o.interface_given = true;
    } else if (a == "--initial-state") {
      const auto p = split(v, ',');
      require(p.size() == 4,
              "--initial-state: expected beta,delta,x,y (4 numbers), got '" + v + "'");
      o.initial = {number("--initial-state beta", p[0]), number("--initial-state delta", p[1]),
                   number("--initial-state x", p[2]), number("--initial-state y", p[3])};
    } else if (a == "--initial-steering") {
      o.initial_steering = number(a, v);
    } else if (a == "--vehicle") {
      auto kv = key_values(a, v, {"L1", "L2", "H", "alpha_max", "alpha_rate_max", "gamma_max"});
      auto& p = o.vehicle;
      if (kv.count("L1")) p.L1 = kv["L1"];
      if (kv.count("L2")) p.L2 = kv["L2"];
      if (kv.count("H")) p.H = kv["H"];
      if (kv.count("alpha_max")) p.alpha_max = kv["alpha_max"];
      if (kv.count("alpha_rate_max")) p.alpha_rate_max = kv["alpha_rate_max"];
      if (kv.count("gamma_max")) p.gamma_max = kv["gamma_max"];
    } else if (a == "--plant") {
      if (v == "lagged") {
        const auto seed = o.plant.seed;
        o.plant = PlantOptions::lagged();
        o.plant.seed = seed;
      } else {
        auto kv = key_values(a, v,
                             {"steering_lag_tau", "dead_time", "pose_noise_std",
                              "heading_noise_std", "understeer_gradient", "wheel_slip"});
        if (kv.count("steering_lag_tau")) o.plant.steering_lag_tau = kv["steering_lag_tau"];
        if (kv.count("dead_time")) o.plant.dead_time = kv["dead_time"];
        if (kv.count("pose_noise_std")) o.plant.pose_noise_std = kv["pose_noise_std"];
        if (kv.count("heading_noise_std")) o.plant.heading_noise_std = kv["heading_noise_std"];
        if (kv.count("understeer_gradient")) {
          o.plant.understeer_gradient = kv["understeer_gradient"];
        }
        if (kv.count("wheel_slip")) o.plant.wheel_slip = kv["wheel_slip"];
      }
    } else if (a == "--seed") {
      const double s = number(a, v);
      require(s >= 0 && s == std::floor(s), "--seed: must be a non-negative integer");
      o.plant.seed = static_cast<std::uint64_t>(s);
    } else if (a == "--heartbeat-timeout") {
      o.sim.heartbeat_timeout = number(a, v);
    } else if (a == "--command-timeout") {
      o.sim.command_timeout = number(a, v);
    } else if (a == "--safety-decel") {
      o.sim.safety_decel = number(a, v);
    } else if (a == "--fault") {
      const auto at = v.find('@');
      require(at != std::string::npos, "--fault: expected KIND@START[+DURATION], got '" + v + "'");
      const auto kind = parse_truck_fault(v.substr(0, at));
      require(kind.has_value(), "--fault: unknown kind '" + v.substr(0, at) +
                                    "' (drop-feedback, freeze-pose, corrupt-checksum, "
                                    "driver-override)");
      const std::string when = v.substr(at + 1);
      const auto plus = when.find('+');
      const double start = number("--fault start", when.substr(0, plus));
      double end = std::numeric_limits<double>::infinity();
      if (plus != std::string::npos) {
        const double d = number("--fault duration", when.substr(plus + 1));
        require(d > 0, "--fault duration: must be > 0");
        end = start + d;
      }
      require(start >= 0, "--fault start: must be >= 0");
      o.faults.push_back({*kind, start, end});
    } else if (a == "--control-socket") {
      o.control_socket = v;
    } else if (a == "--candump") {
      o.candump = v;
    } else if (a == "--realtime-priority") {
      const double p = number(a, v);
      require(p >= 0 && p <= 99 && p == std::floor(p),
              "--realtime-priority: must be an integer in [0, 99]");
      o.realtime_priority = static_cast<int>(p);
    } else if (a == "--duration") {
      o.duration = number(a, v);
      require(o.duration > 0, "--duration: must be > 0");
    } else {
      throw UsageError{a + ": unknown option"};
    }
  }
  const auto& p = o.vehicle;
  require(p.L1 > 0, "--vehicle L1: must be > 0");
  require(p.L2 > 0, "--vehicle L2: must be > 0");
  require(std::abs(p.H) < p.L1, "--vehicle H: |H| must be < L1");
  // The message set carries steering angles in [-1, 1] rad and rates in [-3, 3] rad/s.
  require(p.alpha_max > 0 && p.alpha_max <= 1.0, "--vehicle alpha_max: must be in (0, 1] rad");
  require(p.alpha_rate_max > 0 && p.alpha_rate_max <= 2.0,
          "--vehicle alpha_rate_max: must be in (0, 2] rad/s");
  require(p.gamma_max > 0 && p.gamma_max < 1.6, "--vehicle gamma_max: must be in (0, 1.6) rad");
  require(std::abs(o.initial_steering) <= p.alpha_max,
          "--initial-steering: must be within [-alpha_max, alpha_max]");
  require(o.plant.steering_lag_tau >= 0, "--plant steering_lag_tau: must be >= 0");
  require(o.plant.dead_time >= 0 && o.plant.dead_time <= 1.0,
          "--plant dead_time: must be in [0, 1] s");
  require(o.plant.pose_noise_std >= 0, "--plant pose_noise_std: must be >= 0");
  require(o.plant.heading_noise_std >= 0, "--plant heading_noise_std: must be >= 0");
  require(o.plant.understeer_gradient >= 0, "--plant understeer_gradient: must be >= 0");
  require(o.plant.wheel_slip >= 0 && o.plant.wheel_slip < 1,
          "--plant wheel_slip: must be in [0, 1)");
  require(o.sim.heartbeat_timeout > 0, "--heartbeat-timeout: must be > 0");
  require(o.sim.command_timeout > 0, "--command-timeout: must be > 0");
  require(o.sim.safety_decel > 0 && o.sim.safety_decel <= 10, "--safety-decel: must be in (0, 10]");
  if (o.transport.type == can::TransportType::Datagram) {
    require(!o.transport.local_path.empty(), "--bus-socket: required with --transport datagram");
    if (o.transport.peer_path.empty()) o.transport.peer_path = o.transport.local_path + ".peer";
    if (!o.interface_given) o.transport.interface = "dpbus0";
  }
  return o;
}

class Runner {
 public:
  Runner(asio::io_context& io, Options o, std::unique_ptr<can::CanTransport> bus)
      : io_(io),
        opt_(std::move(o)),
        bus_(std::move(bus)),
        sim_(opt_.vehicle, opt_.plant, opt_.sim, to_truck_axle(opt_.initial, opt_.vehicle)),
        timer_(io),
        signals_(io, SIGINT, SIGTERM),
        control_(io) {
    for (const auto& f : opt_.faults) sim_.schedule_fault(f.fault, f.start, f.end);
    period_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(opt_.plant.dt));
  }

  void open_control() {
    if (opt_.control_socket.empty()) return;
    ::unlink(opt_.control_socket.c_str());
    control_.open();
    control_.bind(asio::local::datagram_protocol::endpoint(opt_.control_socket));
    receive_control();
  }

  void run() {
    bus_->start(
        [this](const can::CanFrame& f) { sim_.receive(f); },
        [this](const can::BusEvent& e) { std::cerr << "trucksim: bus event: " << e.text << "\n"; });
    signals_.async_wait([this](const boost::system::error_code& ec, int) {
      if (!ec) finish();
    });
    if (auto why = can::set_realtime_priority(opt_.realtime_priority); !why.empty())
      std::cerr << "trucksim: normal scheduling (" << why << ")\n";
    if (opt_.realtime_priority > 0) {
      if (auto why = can::lock_memory(); !why.empty())
        std::cerr << "trucksim: memory not locked (" << why << ")\n";
    }
    start_ = std::chrono::steady_clock::now();
    next_ = start_ + period_;
    arm();
    std::cout << "trucksim: ready" << std::endl;
    io_.run();
  }

  int summary() const {
    const auto s = bus_->stats();
    std::cerr << "trucksim: " << steps_ << " steps (" << sim_.time() << " s simulated), sent "
              << s.tx_frames << " frames, dropped " << s.tx_dropped << ", received " << s.rx_frames
              << " (" << sim_.counters().commands << " valid commands, "
              << sim_.counters().invalid_commands << " rejected), late periods " << late_
              << ", encode failures " << sim_.counters().encode_failures << "\n";
    if (!sim_.last_encode_error().empty()) {
      std::cerr << "trucksim: last encode failure: " << sim_.last_encode_error() << "\n";
    }
    return 0;
  }

 private:
  void arm() {
    timer_.expires_at(next_);
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      tick();
    });
  }

  // Absolute deadlines on the steady clock: simulated time tracks real time, and a late wake-up
  // catches up (at most 10 periods at once, beyond that the schedule restarts from now).
  void tick() {
    const auto now = std::chrono::steady_clock::now();
    int n = 0;
    while (next_ <= now && n < 10) {
      for (const auto& f : sim_.step()) send(f);
      ++steps_;
      ++n;
      next_ += period_;
    }
    if (n > 1) late_ += static_cast<std::uint64_t>(n - 1);
    if (next_ <= now) next_ = now + period_;
    if (sim_.time() >= opt_.duration - 1e-9) return finish();
    arm();
  }

  void send(const can::CanFrame& f) {
    const auto r = bus_->send(f);
    if (!r.ok() && r.status != can::CanStatus::PeerAbsent && !warned_) {
      warned_ = true;
      std::cerr << "trucksim: send failed: " << r.error << "\n";
    }
  }

  void receive_control() {
    control_.async_receive_from(
        asio::buffer(control_buf_), control_peer_,
        [this](const boost::system::error_code& ec, std::size_t n) {
          if (ec) return;
          const std::string reply = control(std::string(control_buf_.data(), n));
          if (!control_peer_.path().empty()) {
            boost::system::error_code ignored;
            control_.send_to(asio::buffer(reply), control_peer_, 0, ignored);
          }
          receive_control();
        });
  }

  // "KIND on", "KIND off" or "KIND SECONDS"; answers "ok" or "error: why".
  std::string control(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    const auto sp = text.find(' ');
    const auto kind = parse_truck_fault(text.substr(0, sp));
    if (!kind || sp == std::string::npos) {
      return "error: expected 'KIND on|off|SECONDS', got '" + text + "'";
    }
    const std::string arg = text.substr(sp + 1);
    const double t = sim_.time();
    if (arg == "on") {
      sim_.schedule_fault(*kind, t);
    } else if (arg == "off") {
      sim_.clear_fault(*kind);
    } else {
      try {
        const double d = number("duration", arg);
        if (d <= 0) return "error: duration must be > 0";
        sim_.schedule_fault(*kind, t, t + d);
      } catch (const UsageError& e) {
        return "error: " + e.what;
      }
    }
    std::cerr << "trucksim: t=" << t << " s: " << text << "\n";
    return "ok";
  }

  void finish() {
    timer_.cancel();
    signals_.cancel();
    bus_->stop();
    boost::system::error_code ec;
    control_.close(ec);
    if (!opt_.control_socket.empty()) ::unlink(opt_.control_socket.c_str());
    io_.stop();
  }

  asio::io_context& io_;
  Options opt_;
  std::unique_ptr<can::CanTransport> bus_;
  TruckSim sim_;
  asio::steady_timer timer_;
  asio::signal_set signals_;
  asio::local::datagram_protocol::socket control_;
  asio::local::datagram_protocol::endpoint control_peer_;
  std::array<char, 256> control_buf_{};
  std::chrono::steady_clock::duration period_{};
  std::chrono::steady_clock::time_point start_, next_;
  std::uint64_t steps_ = 0, late_ = 0;
  bool warned_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  try {
    opt = parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "dockpilot-trucksim: " << e.what << "\n" << kUsage;
    return 2;
  }
  asio::io_context io;
  auto bus = can::CanTransport::open(io, opt.transport);
  if (!bus.ok()) {
    std::cerr << "dockpilot-trucksim: " << bus.error << "\n";
    return 1;
  }
  try {
    if (!opt.candump.empty()) bus.value->set_log(std::make_shared<can::CandumpWriter>(opt.candump));
    Runner runner(io, opt, std::move(bus.value));
    runner.open_control();
    runner.run();
    return runner.summary();
  } catch (const std::exception& e) {
    std::cerr << "dockpilot-trucksim: " << e.what() << "\n";
    return 1;
  }
}
