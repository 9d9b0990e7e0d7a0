#include "daemon/Config.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <type_traits>
#include <utility>

#include <boost/asio/ip/address.hpp>
#include <nlohmann/json.hpp>

#include "daemon/JsonUtil.hpp"
#include "daemon/VehicleJson.hpp"
#include "io/DataDir.hpp"

namespace dockpilot::server {

namespace fs = std::filesystem;
using nlohmann::json;

static std::string resolve(const fs::path& base, const std::string& p) {
  fs::path path(p);
  if (path.is_relative()) path = base / path;
  return path.lexically_normal().string();
}

static void parse_listen(const std::string& s, const std::string& what, Config& c) {
  auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= s.size())
    throw ConfigError(what + ": expected HOST:PORT, got '" + s + "'");
  std::string port = s.substr(colon + 1);
  for (char ch : port)
    if (ch < '0' || ch > '9')
      throw ConfigError(what + ": port must be a number, got '" + port + "'");
  unsigned long p = std::stoul(port);
  if (p > 65535) throw ConfigError(what + ": port must be <= 65535");
  c.listen_host = s.substr(0, colon);
  c.listen_port = static_cast<unsigned short>(p);
}

namespace {

using Kind = SettingTable::Kind;
using Row = SettingTable::Row;

// Row builders: `field` returns the member a setting lands in, so a row reads its default from a
// default Config and writes the file's value through the same accessor. `row` has the fields
// every row has.
Row row(std::string pointer, Kind kind, std::string unit, std::string description) {
  Row r;
  r.pointer = std::move(pointer);
  r.kind = kind;
  r.unit = std::move(unit);
  r.description = std::move(description);
  return r;
}

// A Number or Integer row: `field` returns the member, of any arithmetic type.
template <class Field>
Row numeric(Kind kind, std::string pointer, std::string unit, std::string description,
            Field field, std::optional<double> min, bool min_exclusive,
            std::optional<double> max) {
  using T = std::remove_reference_t<decltype(field(std::declval<Config&>()))>;
  Row r = row(std::move(pointer), kind, std::move(unit), std::move(description));
  r.min = min;
  r.min_exclusive = min_exclusive;
  r.max = max;
  r.set = [field](Config& c, const json& v, const std::string&) {
    field(c) = static_cast<T>(v.get<double>());
  };
  r.get = [field](Config& c) { return json(field(c)); };
  return r;
}

template <class Field>
Row number(std::string pointer, std::string unit, std::string description, Field field,
           std::optional<double> min, bool min_exclusive, std::optional<double> max = {}) {
  return numeric(Kind::Number, std::move(pointer), std::move(unit), std::move(description), field,
                 min, min_exclusive, max);
}

template <class Field>
Row integer(std::string pointer, std::string unit, std::string description, Field field,
            double min, std::optional<double> max = {}) {
  return numeric(Kind::Integer, std::move(pointer), std::move(unit), std::move(description),
                 field, min, false, max);
}

template <class Field>
Row boolean(std::string pointer, std::string description, Field field) {
  Row r = row(std::move(pointer), Kind::Boolean, "", std::move(description));
  r.set = [field](Config& c, const json& v, const std::string&) { field(c) = v.get<bool>(); };
  r.get = [field](Config& c) { return json(field(c)); };
  return r;
}

template <class Field>
Row text(std::string pointer, Kind kind, std::string description, Field field) {
  Row r = row(std::move(pointer), kind, "", std::move(description));
  r.set = [field](Config& c, const json& v, const std::string&) {
    field(c) = v.get<std::string>();
  };
  r.get = [field](Config& c) { return json(field(c)); };
  return r;
}

Row with_fallback(Row r, json fallback) {
  r.fallback = std::move(fallback);
  return r;
}

Row with_note(Row r, std::string note) {
  r.note = std::move(note);
  return r;
}

Row object(std::string pointer, std::string description, SettingTable::Setter set) {
  Row r = row(std::move(pointer), Kind::Object, "", std::move(description));
  r.set = std::move(set);
  return r;
}

// A directory the daemon reads at start-up (schemas, migrations): it must exist.
template <class Field>
Row required_directory(std::string pointer, std::string description, std::string example,
                       Field field) {
  Row r = text(std::move(pointer), Kind::Path, std::move(description), field);
  r.required = true;
  r.example = std::move(example);
  r.set = [field](Config& c, const json& v, const std::string& ptr) {
    if (!fs::is_directory(v.get<std::string>()))
      throw_invalid(ptr, "not a directory: " + v.get<std::string>());
    field(c) = v.get<std::string>();
  };
  return r;
}

// Plain text, or "sha256:<64 hex>": the SHA-256 of the plain text (`printf %s TOKEN |
// sha256sum`), so the file does not hold the secret.
std::vector<ApiToken> tokens_from_json(const json& toks) {
  if (!toks.is_array() || toks.empty()) throw_invalid("/tokens", "must be a non-empty array");
  std::vector<ApiToken> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < toks.size(); ++i) {
    std::string p = pointer_child("/tokens", i);
    ApiToken t;
    t.name = get_string(toks[i], "name", p);
    t.token = get_string(toks[i], "token", p);
    const bool hashed = t.token.rfind(kSha256Prefix, 0) == 0;
    if (!hashed && t.token.size() < 16)
      throw_invalid(pointer_child(p, "token"), "must be at least 16 characters");
    auto digest = configured_token_digest(t.token);
    if (!digest)
      throw_invalid(pointer_child(p, "token"),
                    "a hashed token is \"sha256:\" followed by the 64 hex digits of the token's "
                    "SHA-256 (got " +
                        std::to_string(t.token.size() - std::string(kSha256Prefix).size()) +
                        " characters, or not all hex digits)");
    // A hashed and a plain form of the same secret are the same token.
    if (!seen.insert(to_hex(*digest)).second)
      throw_invalid(pointer_child(p, "token"), "duplicate token");
    auto role = parse_role(get_string(toks[i], "role", p));
    if (!role) throw_invalid(pointer_child(p, "role"), "must be \"viewer\" or \"operator\"");
    t.role = *role;
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<Row> daemon_rows() {
  std::vector<Row> rows;
  auto add = [&](Row r) { rows.push_back(std::move(r)); };

  Row listen = text("/listen", Kind::String, "address to serve on (port 0 = any free port)",
                      [](Config& c) -> std::string& { return c.listen_host; });
  listen.set = [](Config& c, const json& v, const std::string& ptr) {
    try {
      parse_listen(v.get<std::string>(), ptr, c);
    } catch (const ConfigError& e) {
      throw_invalid(ptr, e.what());
    }
  };
  listen.get = [](Config& c) { return json(c.listen_host + ":" + std::to_string(c.listen_port)); };
  add(listen);
  Row db = text("/db", Kind::Path, "SQLite database (the --db flag overrides it; one is required)",
                  [](Config& c) -> std::string& { return c.db_path; });
  db.example = "../dockpilot.db";
  add(db);
  Row log = text("/log_level", Kind::String, "log level (the --log-level flag overrides it)",
                   [](Config& c) -> std::string& { return c.log_level; });
  log.choices = {"trace", "debug", "info", "warn", "error"};
  add(log);

  add(required_directory("/paths/schemas", "the api/schemas directory", "../api/schemas",
                         [](Config& c) -> std::string& { return c.schemas_dir; }));
  add(required_directory("/paths/migrations", "the migrations directory", "../migrations",
                         [](Config& c) -> std::string& { return c.migrations_dir; }));
  Row web = text("/paths/web", Kind::Path,
                   "HMI files served at / (\"\" = none); may not exist yet (HMI not built)",
                   [](Config& c) -> std::string& { return c.web_dir; });
  // The built HMI in io::data_dir() (this source tree's web/dist, or an installed prefix's)
  // unless the file names another web root.
  web.fallback = (io::data_dir() / "web" / "dist").string();
  web.default_text = "web/dist of the data directory";
  web.example = "../web/dist";
  web.set = [](Config& c, const json& v, const std::string& ptr) {
    c.web_dir = v.get<std::string>();
    // A web root not built yet is allowed (the daemon then answers / with how to build it).
    if (!c.web_dir.empty() && fs::exists(c.web_dir) && !fs::is_directory(c.web_dir))
      throw_invalid(ptr, "not a directory: " + c.web_dir);
  };
  add(web);

  Row seeds = object("/seed_scenarios",
                     "scene files stored on the first start (an empty scenario table)",
                     [](Config&, const json&, const std::string&) {});
  seeds.example = json::array(
      {"../data/scenes/docking_station.json", "../data/scenes/docking_station_yard_entrance.json"});
  add(seeds);  // read by read_file_settings: the paths resolve against the file's directory

  add(integer("/http/body_limit_bytes", "bytes", "larger request bodies get 413",
              [](Config& c) -> std::size_t& { return c.body_limit; }, 1));
  add(number("/http/timeout_s", "s", "read/write timeout of an HTTP exchange",
             [](Config& c) -> double& { return c.http_timeout_s; }, 0, true));
  add(integer("/http/io_threads", "", "threads running the network io_context",
              [](Config& c) -> int& { return c.io_threads; }, 1));
  add(integer("/http/max_connections", "",
              "open TCP connections (HTTP and WebSocket); one more is answered 503",
              [](Config& c) -> std::size_t& { return c.max_connections; }, 1));
  add(boolean("/http/allow_insecure",
              "plain HTTP on a non-loopback address (as the --allow-insecure flag)",
              [](Config& c) -> bool& { return c.allow_insecure; }));
  for (const char* key : {"certificate", "private_key"}) {
    Row pem = text(std::string("/http/tls/") + key, Kind::Path,
                     std::string("PEM ") + (key == std::string("certificate")
                                                ? "certificate chain (the server's first)"
                                                : "private key of that certificate") +
                         ": with both, HTTPS and WSS only",
                     key == std::string("certificate")
                         ? +[](Config& c) -> std::string& { return c.tls.certificate; }
                         : +[](Config& c) -> std::string& { return c.tls.private_key; });
    const bool cert = key == std::string("certificate");
    pem.in_example = false;
    pem.set = [cert](Config& c, const json& v, const std::string& ptr) {
      const std::string file = v.get<std::string>();
      if (!fs::is_regular_file(file)) throw_invalid(ptr, "no such file: " + file);
      if (!std::ifstream(file)) throw_invalid(ptr, "cannot read " + file);
      (cert ? c.tls.certificate : c.tls.private_key) = file;
    };
    add(pem);
  }

  add(number("/telemetry/rate_hz", "Hz", "WebSocket state rate",
             [](Config& c) -> double& { return c.telemetry_rate_hz; }, 0, true, 100));
  add(integer("/telemetry/ws_queue_limit", "", "messages queued per client before the oldest drop",
              [](Config& c) -> std::size_t& { return c.ws_queue_limit; }, 1));
  add(integer("/telemetry/ws_send_buffer_bytes", "bytes",
              "kernel send buffer of a telemetry socket (SO_SNDBUF)",
              [](Config& c) -> std::size_t& { return c.ws_send_buffer; }, 4096));
  add(number("/telemetry/store_flush_interval_s", "s", "telemetry batch period of the store writer",
             [](Config& c) -> double& { return c.store_flush_interval_s; }, 0, true));
  add(integer("/telemetry/max_clients", "", "WebSocket clients at once; one more gets 503",
              [](Config& c) -> std::size_t& { return c.ws_max_clients; }, 1));

  add(integer("/planner/threads", "", "planner pool threads (0: the core count)",
              [](Config& c) -> int& { return c.planner_threads; }, 0));
  add(integer("/planner/search_threads", "",
              "threads of one plan's DrivablePlanSearch (2: the next attempt beside a failing one)",
              [](Config& c) -> int& { return c.planner_search_threads; }, 1, 2));
  add(number("/planner/default_budget_s", "s", "planning budget when a request names none",
             [](Config& c) -> double& { return c.planner_default_budget_s; }, 0, true));
  add(number("/planner/max_budget_s", "s", "largest accepted planning budget",
             [](Config& c) -> double& { return c.planner_max_budget_s; }, 0, true));
  add(integer("/planner/max_queued", "",
              "plans waiting for a planner thread; more: 503 with Retry-After",
              [](Config& c) -> std::size_t& { return c.planner_max_queued; }, 1));
  add(integer("/dynamic_objects/max_objects", "", "moving objects per push; more: 409",
              [](Config& c) -> std::size_t& { return c.max_dynamic_objects; }, 1));

  add(number("/control/period_s", "s", "control loop period (100 Hz)",
             [](Config& c) -> double& { return c.control.period_s; }, 0, true, 0.1));
  // The daemon's cruise speeds, not the thesis's 6.3 cruise setting (SpeedProfile's defaults):
  // they cap plans without a speed profile and the online replanner's new trajectories.
  add(with_fallback(
      number("/control/forward_speed", "m/s", "cruise cap of forward maneuvers",
             [](Config& c) -> double& { return c.control.online.online.speed.v_forward; }, 0,
             true),
      1.0));
  add(with_fallback(
      number("/control/reverse_speed", "m/s", "cruise cap of reverse maneuvers (magnitude)",
             [](Config& c) -> double& { return c.control.online.online.speed.v_reverse; }, 0,
             true),
      0.6));
  add(number("/control/decel", "m/s^2", "controlled-stop deceleration (operator stop)",
             [](Config& c) -> double& { return c.control.decel; }, 0, true));
  add(number("/control/safety_decel", "m/s^2", "controlled stop on a fault",
             [](Config& c) -> double& { return c.control.safety_decel; }, 0, true, 8.0));
  add(integer("/control/realtime_priority", "",
              "SCHED_FIFO priority of the control and CAN threads (0 = normal scheduling)",
              [](Config& c) -> int& { return c.control.realtime_priority; }, 0, 99));
  // A truck standing for an object about to pass waits before taking a detour: the first
  // candidate may be a forward-and-back maneuver of a hundred metres for a pedestrian crossing
  // in 8 s (seen in OnlineReplanning.StopsForAPredictedCrossingThenResumesAndParks). The core's
  // default (0: switch at once) is the thesis's.
  add(with_fallback(
      number("/control/switch_after_s", "s",
             "a run blocked by a moving object waits this long before a detour (4.3.3)",
             [](Config& c) -> double& { return c.control.online.online.switch_after; }, 0,
             false),
      10.0));

  Row vehicle = object("/vehicle", "the truck-semitrailer (every field; VehicleParams, Table 5.1)",
                       [](Config& c, const json& v, const std::string& ptr) {
                         c.vehicle = vehicle_from_json(v, ptr);
                       });
  vehicle.required = true;
  vehicle.example = vehicle_to_json(VehicleParams{});
  add(vehicle);

  Row plant = object("/sim/plant", "the simulated truck's plant (PlantOptions fields; zeros: ideal)",
                     [](Config& c, const json& v, const std::string& ptr) {
                       c.plant = plant_options_from_json(v, ptr);
                     });
  plant.default_text = "the lagged plant: 0.2 s steering lag, 0.1 s dead time, 0.3 s speed lag";
  add(plant);
  Row initial = object("/sim/initial", "where the simulated truck starts (x, y, beta, delta)",
                       [](Config&, const json&, const std::string&) {});  // needs the vehicle
  initial.default_text = "the first seed scene's start";
  add(initial);
  add(number("/sim/time_scale", "",
             "control periods per wall period of the simulated truck (tests, demos)",
             [](Config& c) -> double& { return c.control.time_scale; }, 1, false, 50));

  Row tokens = object("/tokens", "API tokens: name, role (viewer or operator), token (plain, or sha256:<hex> of it)",
                      [](Config& c, const json& v, const std::string&) {
                        c.tokens = tokens_from_json(v);
                      });
  tokens.required = true;
  tokens.required_note = "(no token is built in)";
  tokens.example = json::array(
      {{{"name", "local-operator"}, {"role", "operator"}, {"token", "local-operator-token-change-me"}},
       {{"name", "local-viewer"}, {"role", "viewer"}, {"token", "local-viewer-token-change-me"}}});
  add(tokens);

  Row transport = text("/can/transport", Kind::String,
                         "the truck: in-process simulation, AF_UNIX datagrams, or a CAN bus",
                         [](Config& c) -> std::string& { return c.can.transport; });
  transport.choices = {"sim", "unix", "socketcan"};
  transport.required = true;
  transport.example = "sim";
  add(transport);
  Row interface = text("/can/interface", Kind::String,
                         "socketcan: interface to bind (required); unix: name in candump logs",
                         [](Config& c) -> std::string& { return c.can.interface; });
  interface.in_example = false;
  add(interface);
  for (const char* key : {"local", "remote"}) {
    const bool local = key == std::string("local");
    Row r = text(std::string("/can/") + key, Kind::Path,
                   local ? "unix: this daemon's socket path (required)"
                         : "unix: the truck's socket path (required)",
                   local ? +[](Config& c) -> std::string& { return c.can.local; }
                         : +[](Config& c) -> std::string& { return c.can.remote; });
    r.set = [local](Config& c, const json& v, const std::string&) {
      (local ? c.can.local : c.can.remote) = v.get<std::string>();
    };
    r.in_example = false;
    add(r);
  }
  add(with_note(number("/can/feedback_timeout_s", "s", "older feedback stops the truck",
                       [](Config& c) -> double& { return c.can.feedback_timeout_s; }, 0, true,
                       0.5),
                "a stale truck must stop"));
  add(boolean("/can/candump", "log every frame of each run beside the database",
              [](Config& c) -> bool& { return c.can.candump; }));
  return rows;
}

}  // namespace

const SettingTable& daemon_settings() {
  static const SettingTable table(daemon_rows());
  return table;
}

std::string usage() {
  return "usage: dockpilotd --config FILE [--listen HOST:PORT] [--db PATH] [--log-level LEVEL]\n"
         "                  [--port-file PATH] [--allow-insecure]\n"
         "       dockpilotd --example-config | --settings-markdown | --help\n"
         "  --config FILE      JSON configuration (tokens, vehicle, CAN transport, ...)\n"
         "  --listen HOST:PORT address to serve on (default 127.0.0.1:8080; port 0 = any)\n"
         "  --db PATH          SQLite database (overrides \"db\" in the file)\n"
         "  --log-level LEVEL  trace|debug|info|warn|error (default info)\n"
         "  --port-file PATH   write the bound TCP port to PATH once listening\n"
         "  --allow-insecure   as http/allow_insecure: plain HTTP on a non-loopback address\n"
         "  --example-config   print the example configuration (config/dockpilotd.example.json)\n"
         "  --settings-markdown print the settings table of docs/daemon.md\n"
         "Settings of the file (JSON pointers; default; valid values). Security: docs/daemon.md:\n" +
         daemon_settings().help();
}

static void read_file_settings(const json& j, const fs::path& base, Config& c) {
  daemon_settings().read(j, base, c);

  // What the table cannot say: paths inside arrays, settings that depend on one another.
  if (j.contains("seed_scenarios")) {
    const json& seeds = j.at("seed_scenarios");
    if (!seeds.is_array()) throw_invalid("/seed_scenarios", "must be an array of file paths");
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const std::string ptr = pointer_child("/seed_scenarios", i);
      if (!seeds[i].is_string()) throw_invalid(ptr, "must be a file path");
      const std::string file = resolve(base, seeds[i].get<std::string>());
      if (!fs::is_regular_file(file)) throw_invalid(ptr, "no such file: " + file);
      c.seed_scenarios.push_back(file);
    }
  }
  if (j.contains("http") && j.at("http").contains("tls")) {
    for (const char* key : {"certificate", "private_key"})
      if (!j.at("http").at("tls").contains(key))
        throw_invalid(pointer_child("/http/tls", key),
                      "is required with /http/tls (a PEM file; relative to this file)");
  }

  const bool sim_initial_given = j.contains("sim") && j.at("sim").contains("initial");
  if (sim_initial_given) {
    c.sim_initial = trailer_state_from_json(j.at("sim").at("initial"), "/sim/initial", c.vehicle);
  } else if (!c.seed_scenarios.empty()) {
    // Without sim/initial the simulated truck stands where the first seed scene starts (inside
    // its yard), not at the world origin (a corner of the yard, the rig half outside it).
    std::ifstream in(c.seed_scenarios.front());
    const json scene = json::parse(in, nullptr, false);
    if (!scene.is_discarded() && scene.is_object() && scene.contains("initial")) {
      try {
        c.sim_initial = trailer_state_from_json(scene.at("initial"), "/sim/initial", c.vehicle);
      } catch (const std::exception&) {
        // A seed scene with an invalid start is reported when it is stored; the origin stays.
      }
    }
  }
  c.plant.dt = c.control.period_s;

  if (c.can.feedback_timeout_s < 2 * c.control.period_s)
    throw_invalid("/can/feedback_timeout_s", "must be at least two control periods");
  if (c.can.transport == "unix") {
    if (c.can.local.empty()) throw_invalid("/can/local", "is required with transport \"unix\"");
    if (c.can.remote.empty()) throw_invalid("/can/remote", "is required with transport \"unix\"");
    if (c.can.local == c.can.remote) throw_invalid("/can/remote", "must differ from /can/local");
    if (c.can.interface.empty()) c.can.interface = "dpbus0";
  } else if (c.can.transport == "socketcan") {
    if (c.can.interface.empty())
      throw_invalid("/can/interface", "is required with transport \"socketcan\" (e.g. can0)");
  }
  if (c.can.transport != "sim" && c.control.time_scale != 1.0)
    throw_invalid("/sim/time_scale",
                  "must be 1 with a CAN truck (only the simulated truck runs faster than real time)");
  if (c.can.transport != "sim") {
    // The message set's ranges (SteeringCommand.TargetAngle, RateLimit).
    if (c.vehicle.alpha_max > 1.0)
      throw_invalid("/vehicle/alpha_max", "must be <= 1 rad with a CAN truck (message range)");
    if (c.vehicle.alpha_rate_max > 2.0)
      throw_invalid("/vehicle/alpha_rate_max",
                    "must be <= 2 rad/s with a CAN truck (message range)");
  }
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost") return true;
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address(host, ec);
  return !ec && a.is_loopback();
}

// Issue 14 item 8: tokens and commands in plain text only on this machine. Checked after the
// flags, so that --listen cannot bypass it.
static void check_listen_security(const Config& c) {
  if (c.tls.enabled() || c.allow_insecure || is_loopback_host(c.listen_host)) return;
  throw ConfigError("listen address " + c.listen_host + ":" + std::to_string(c.listen_port) +
                    " is not a loopback address and no TLS is configured: bearer tokens and "
                    "commands would cross the network in plain text. Set /http/tls "
                    "(certificate and private_key) in " +
                    c.config_path +
                    ", or, on a network you trust, \"allow_insecure\": true in /http "
                    "(/http/allow_insecure; or the --allow-insecure flag)");
}

Config load_config(const std::vector<std::string>& args) {
  Config c;
  std::string listen_flag, db_flag, log_flag;
  bool allow_insecure_flag = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw ConfigError(a + ": needs a value");
      return args[++i];
    };
    if (a == "--config")
      c.config_path = value();
    else if (a == "--listen")
      listen_flag = value();
    else if (a == "--db")
      db_flag = value();
    else if (a == "--log-level")
      log_flag = value();
    else if (a == "--port-file")
      c.port_file = value();
    else if (a == "--allow-insecure")
      allow_insecure_flag = true;
    else
      throw ConfigError("unknown argument '" + a + "'\n" + usage());
  }
  if (c.config_path.empty())
    throw ConfigError("--config: required (tokens and vehicle come from the file)");
  std::ifstream in(c.config_path);
  if (!in) throw ConfigError("--config: cannot read '" + c.config_path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  fs::path base = fs::absolute(c.config_path).parent_path();
  try {
    json j = parse_json_body(ss.str());
    read_file_settings(j, base, c);
  } catch (const ApiError& e) {
    throw ConfigError(c.config_path + ": " + (e.pointer.empty() ? "" : e.pointer + ": ") +
                      e.message);
  }
  if (!listen_flag.empty()) parse_listen(listen_flag, "--listen", c);
  if (!db_flag.empty()) c.db_path = db_flag;
  if (!log_flag.empty()) c.log_level = log_flag;
  if (allow_insecure_flag) c.allow_insecure = true;
  static const std::set<std::string> levels{"trace", "debug", "info", "warn", "error"};
  check_listen_security(c);
  if (!levels.count(c.log_level))
    throw ConfigError("log level: must be trace|debug|info|warn|error, got '" + c.log_level + "'");
  if (c.db_path.empty()) throw ConfigError("--db: required (or \"db\" in the config file)");
  if (c.planner_threads == 0) c.planner_threads = std::max(1u, std::thread::hardware_concurrency());
  if (c.planner_default_budget_s > c.planner_max_budget_s)
    throw ConfigError(c.config_path + ": /planner/default_budget_s: must be <= max_budget_s");
  return c;
}

}  // namespace dockpilot::server
