#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/Auth.hpp"
#include "daemon/ControlLoop.hpp"
#include "daemon/SettingTable.hpp"
#include "dockpilot/model/PlantModel.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"

namespace dockpilot::server {

/// A start-up configuration error; what() names the setting and why.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The truck ("can" in the file): "sim" is the in-process plant model; "unix" talks the CAN
/// message set (api/can/dockpilot.dbc) as struct can_frame datagrams over AF_UNIX sockets (to
/// dockpilot-trucksim); "socketcan" opens a PF_CAN raw socket on a named interface (a real bus).
struct CanConfig {
  std::string transport;  ///< "sim" | "unix" | "socketcan" (required)
  /// socketcan: interface to bind (required, e.g. can0, vcan0); unix: the name written into the
  /// candump logs (default "dpbus0").
  std::string interface;
  std::string local;                ///< unix: this daemon's socket path (required)
  std::string remote;               ///< unix: the truck's socket path (required)
  double feedback_timeout_s = 0.1;  ///< [s] older feedback stops the truck (issue 7: 100 ms)
  bool candump = true;              ///< log every frame of each run beside the database
};

/// HTTPS and WSS ("http/tls"): when both files are named, every connection must be TLS (a
/// plain HTTP request is answered 400 and closed, never routed).
struct TlsConfig {
  std::string certificate;  ///< PEM certificate chain (the server's first), resolved path
  std::string private_key;  ///< PEM private key of that certificate, resolved path
  bool enabled() const { return !certificate.empty(); }
};

/// Whether `host` (an IP address or "localhost") is a loopback address (127.0.0.0/8, ::1).
bool is_loopback_host(const std::string& host);

/// Everything dockpilotd needs. The file's settings, their ranges and defaults are declared once,
/// in daemon_settings() (Config.cpp); the defaults it does not state are the member initializers
/// here and in the parameter structs held (ControlLoop::Params, PlantOptions, VehicleParams).
struct Config {
  std::string config_path;  ///< --config FILE (required)
  std::string listen_host = "127.0.0.1";
  unsigned short listen_port = 8080;  ///< --listen HOST:PORT; port 0 picks a free port
  std::string db_path;                ///< --db PATH or "db" in the file (required, one of them)
  std::string port_file;              ///< --port-file PATH: write the bound port there (tests)
  std::string log_level = "info";     ///< --log-level or "log_level": trace|debug|info|warn|error

  // Paths, relative ones resolved against the config file's directory.
  std::string schemas_dir;     ///< "paths/schemas" (required): the api/schemas directory
  std::string migrations_dir;  ///< "paths/migrations" (required): the migrations directory
  std::vector<std::string> seed_scenarios;  ///< "seed_scenarios": scene files stored on the first
                                            ///< start (empty scenario table)
  std::string web_dir;  ///< "paths/web": HMI files served at / (default: this tree's web/dist;
                        ///< "" = none); may not exist yet (HMI not built)

  // HTTP ("http").
  std::size_t body_limit = 1 << 20;  ///< [bytes] larger request bodies get 413
  double http_timeout_s = 30.0;      ///< [s] read/write timeout of an HTTP exchange
  int io_threads = 2;                ///< threads running the network io_context
  /// Open TCP connections (HTTP and WebSocket) served at once; one more is answered 503 with
  /// Retry-After and closed ("http/max_connections").
  std::size_t max_connections = 128;
  TlsConfig tls;  ///< "http/tls"
  /// "http/allow_insecure": listen on a non-loopback address without TLS. Without it (or TLS)
  /// such a listen address is a start-up error.
  bool allow_insecure = false;

  // Telemetry ("telemetry").
  double telemetry_rate_hz = 20.0;  ///< WebSocket state rate
  std::size_t ws_queue_limit = 64;  ///< messages queued per client before the oldest drop
  /// Telemetry WebSocket clients at once; one more handshake gets 503 ("telemetry/max_clients").
  std::size_t ws_max_clients = 32;
  /// [bytes] kernel send buffer of a telemetry socket (SO_SNDBUF). Bounded so a stalled client's
  /// backlog sits in the daemon's drop-oldest queue, not megabytes of stale kernel buffer.
  std::size_t ws_send_buffer = 64 * 1024;
  double store_flush_interval_s = 0.2;  ///< [s] telemetry batch period of the store writer

  // Planner ("planner").
  int planner_threads = 0;                ///< 0: the core count
  /// Threads of one plan's DrivablePlanSearch (planner.search_threads, 1 or 2): 2 runs the
  /// attempt after a failing one beside it (same result, less wall time on idle cores, more
  /// CPU; the planner pool's threads already share the cores).
  int planner_search_threads = 1;
  double planner_default_budget_s = 5.0;  ///< [s] budget when a request names none
  double planner_max_budget_s = 60.0;     ///< [s] largest accepted budget
  /// Plans waiting for a planner thread; beyond it POST /api/v1/plans answers 503 with
  /// Retry-After and stores nothing ("planner/max_queued").
  std::size_t planner_max_queued = 64;

  /// Moving objects one POST /api/v1/dynamic-objects may push; more: 409, nothing replaced
  /// ("dynamic_objects/max_objects").
  std::size_t max_dynamic_objects = 256;

  /// "control" and "sim/time_scale": the control loop's own parameters, read into it directly
  /// (the daemon's cruise speeds are its online replanner's, control.online.online.speed).
  ControlLoop::Params control;
  /// [m/s] the daemon's cruise caps, forward and reverse (magnitude): "control/forward_speed",
  /// "control/reverse_speed"; they also profile plans that come without a speed profile.
  double forward_speed() const { return control.online.online.speed.v_forward; }
  double reverse_speed() const { return control.online.online.speed.v_reverse; }

  VehicleParams vehicle;         ///< "vehicle" (required, every field)
  /// "sim/plant" options of the simulated truck; default and keys not given: the lagged plant
  /// (0.2 s steering lag, 0.1 s dead time, 0.3 s speed lag); zeros give the ideal one.
  PlantOptions plant = PlantOptions::lagged();
  TrailerAxleState sim_initial;  ///< "sim/initial": where the simulated truck starts
  std::vector<ApiToken> tokens;  ///< "tokens" (required, at least one)
  CanConfig can;                 ///< "can" (required)
};

/// The settings of the configuration file (issue 16 item 3): reading, defaults, ranges,
/// usage(), config/dockpilotd.example.json and the table in docs/daemon.md all come from it.
const SettingTable& daemon_settings();

/// Reads flags and the config file. Throws ConfigError naming the flag or the JSON pointer of
/// the setting. `--help`, `--example-config` and `--settings-markdown` are handled by the caller
/// (see usage()).
Config load_config(const std::vector<std::string>& args);
std::string usage();

}  // namespace dockpilot::server
