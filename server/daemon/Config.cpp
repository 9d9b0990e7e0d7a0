#include "daemon/Config.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <boost/asio/ip/address.hpp>
#include <nlohmann/json.hpp>

#include "daemon/JsonUtil.hpp"
#include "daemon/VehicleJson.hpp"
#include "io/DataDir.hpp"

namespace dockpilot::server {

namespace fs = std::filesystem;
using nlohmann::json;

std::string usage() {
  return "usage: dockpilotd --config FILE [--listen HOST:PORT] [--db PATH] [--log-level LEVEL]\n"
         "                  [--port-file PATH] [--allow-insecure]\n"
         "  --config FILE      JSON configuration (tokens, vehicle, CAN transport, ...)\n"
         "  --listen HOST:PORT address to serve on (default 127.0.0.1:8080; port 0 = any)\n"
         "  --db PATH          SQLite database (overrides \"db\" in the file)\n"
         "  --log-level LEVEL  trace|debug|info|warn|error (default info)\n"
         "  --port-file PATH   write the bound TCP port to PATH once listening\n"
         "  --allow-insecure   as http/allow_insecure: plain HTTP on a non-loopback address\n"
         "Bounds (in the file; config/dockpilotd.example.json lists every setting):\n"
         "  http/max_connections          open connections (default 128; more: 503)\n"
         "  telemetry/max_clients         WebSocket clients (default 32; more: 503)\n"
         "  planner/max_queued            plans waiting (default 64; more: 503 + Retry-After)\n"
         "  dynamic_objects/max_objects   objects per push (default 256; more: 409)\n"
         "Security (docs/daemon.md \"Security\"):\n"
         "  http/tls/certificate, http/tls/private_key  PEM files: serve HTTPS and WSS only\n"
         "  http/allow_insecure           plain HTTP on a non-loopback address (default false)\n"
         "  tokens/N/token                plain, or \"sha256:<hex>\" of the token\n";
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

static std::string resolve(const fs::path& base, const std::string& p) {
  fs::path path(p);
  if (path.is_relative()) path = base / path;
  return path.lexically_normal().string();
}

static void check_keys(const json& obj, const std::string& ptr, std::set<std::string> allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!allowed.count(it.key())) throw_invalid(pointer_child(ptr, it.key()), "unknown setting");
  }
}

static void read_file_settings(const json& j, const fs::path& base, Config& c) {
  if (!j.is_object()) throw_invalid("", "the configuration must be a JSON object");
  check_keys(j, "",
             {"listen", "db", "log_level", "paths", "http", "telemetry", "planner", "control",
              "vehicle", "sim", "tokens", "can", "seed_scenarios", "dynamic_objects"});
  if (j.contains("listen")) {
    try {
      parse_listen(get_string(j, "listen", ""), "/listen", c);
    } catch (const ConfigError& e) {
      throw_invalid("/listen", e.what());
    }
  }
  if (j.contains("db")) c.db_path = resolve(base, get_string(j, "db", ""));
  c.log_level = get_string_or(j, "log_level", "", c.log_level);

  const json& paths = get_object(j, "paths", "");
  check_keys(paths, "/paths", {"schemas", "migrations", "web"});
  c.schemas_dir = resolve(base, get_string(paths, "schemas", "/paths"));
  c.migrations_dir = resolve(base, get_string(paths, "migrations", "/paths"));
  // The built HMI in data_dir() (this source tree's web/dist, or an installed prefix's) unless
  // the file names another web root ("" serves none).
  if (paths.contains("web")) {
    const std::string web = get_string(paths, "web", "/paths");
    c.web_dir = web.empty() ? "" : resolve(base, web);
  } else {
    c.web_dir = (io::data_dir() / "web" / "dist").string();
  }
  if (!fs::is_directory(c.schemas_dir))
    throw_invalid("/paths/schemas", "not a directory: " + c.schemas_dir);
  if (!fs::is_directory(c.migrations_dir))
    throw_invalid("/paths/migrations", "not a directory: " + c.migrations_dir);
  // A web root not built yet is allowed (the daemon then answers / with how to build it).
  if (!c.web_dir.empty() && fs::exists(c.web_dir) && !fs::is_directory(c.web_dir))
    throw_invalid("/paths/web", "not a directory: " + c.web_dir);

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

  auto positive = [](const json& o, const std::string& ptr, const char* key, double fallback) {
    double v = get_number_or(o, key, ptr, fallback);
    if (!(v > 0)) throw_invalid(pointer_child(ptr, key), "must be > 0");
    return v;
  };
  auto count = [&](const json& o, const std::string& ptr, const char* key, double fallback,
                   double min) {
    double v = get_number_or(o, key, ptr, fallback);
    if (v != std::floor(v) || v < min || v > 1e9)
      throw_invalid(pointer_child(ptr, key), "must be an integer >= " + std::to_string(int(min)));
    return v;
  };

  if (j.contains("http")) {
    const json& h = get_object(j, "http", "");
    check_keys(h, "/http",
               {"body_limit_bytes", "timeout_s", "io_threads", "max_connections", "tls",
                "allow_insecure"});
    c.body_limit =
        static_cast<std::size_t>(count(h, "/http", "body_limit_bytes", double(c.body_limit), 1));
    c.http_timeout_s = positive(h, "/http", "timeout_s", c.http_timeout_s);
    c.io_threads = static_cast<int>(count(h, "/http", "io_threads", c.io_threads, 1));
    c.max_connections = static_cast<std::size_t>(
        count(h, "/http", "max_connections", double(c.max_connections), 1));
    if (h.contains("allow_insecure")) {
      if (!h.at("allow_insecure").is_boolean())
        throw_invalid("/http/allow_insecure", "must be true or false");
      c.allow_insecure = h.at("allow_insecure").get<bool>();
    }
    if (h.contains("tls")) {
      const json& t = get_object(h, "tls", "/http");
      check_keys(t, "/http/tls", {"certificate", "private_key"});
      auto pem_file = [&](const char* key) {
        const std::string ptr = pointer_child("/http/tls", key);
        if (!t.contains(key))
          throw_invalid(ptr, "is required with /http/tls (a PEM file; relative to this file)");
        const std::string file = resolve(base, get_string(t, key, "/http/tls"));
        if (!fs::is_regular_file(file)) throw_invalid(ptr, "no such file: " + file);
        if (!std::ifstream(file)) throw_invalid(ptr, "cannot read " + file);
        return file;
      };
      c.tls.certificate = pem_file("certificate");
      c.tls.private_key = pem_file("private_key");
    }
  }
  if (j.contains("telemetry")) {
    const json& t = get_object(j, "telemetry", "");
    check_keys(t, "/telemetry",
               {"rate_hz", "ws_queue_limit", "ws_send_buffer_bytes", "store_flush_interval_s",
                "max_clients"});
    c.telemetry_rate_hz = positive(t, "/telemetry", "rate_hz", c.telemetry_rate_hz);
    if (c.telemetry_rate_hz > 100) throw_invalid("/telemetry/rate_hz", "must be <= 100");
    c.ws_queue_limit = static_cast<std::size_t>(
        count(t, "/telemetry", "ws_queue_limit", double(c.ws_queue_limit), 1));
    c.ws_send_buffer = static_cast<std::size_t>(
        count(t, "/telemetry", "ws_send_buffer_bytes", double(c.ws_send_buffer), 4096));
    c.store_flush_interval_s =
        positive(t, "/telemetry", "store_flush_interval_s", c.store_flush_interval_s);
    c.ws_max_clients = static_cast<std::size_t>(
        count(t, "/telemetry", "max_clients", double(c.ws_max_clients), 1));
  }
  if (j.contains("planner")) {
    const json& p = get_object(j, "planner", "");
    check_keys(p, "/planner",
               {"threads", "search_threads", "default_budget_s", "max_budget_s", "max_queued"});
    c.planner_threads = static_cast<int>(count(p, "/planner", "threads", c.planner_threads, 0));
    c.planner_search_threads =
        static_cast<int>(count(p, "/planner", "search_threads", c.planner_search_threads, 1));
    if (c.planner_search_threads > 2)
      throw_invalid("/planner/search_threads", "must be 1 or 2");
    c.planner_default_budget_s =
        positive(p, "/planner", "default_budget_s", c.planner_default_budget_s);
    c.planner_max_budget_s = positive(p, "/planner", "max_budget_s", c.planner_max_budget_s);
    c.planner_max_queued = static_cast<std::size_t>(
        count(p, "/planner", "max_queued", double(c.planner_max_queued), 1));
  }
  if (j.contains("dynamic_objects")) {
    const json& d = get_object(j, "dynamic_objects", "");
    check_keys(d, "/dynamic_objects", {"max_objects"});
    c.max_dynamic_objects = static_cast<std::size_t>(
        count(d, "/dynamic_objects", "max_objects", double(c.max_dynamic_objects), 1));
  }
  if (j.contains("control")) {
    const json& k = get_object(j, "control", "");
    check_keys(k, "/control",
               {"period_s", "forward_speed", "reverse_speed", "decel", "safety_decel",
                "realtime_priority"});
    c.control_period_s = positive(k, "/control", "period_s", c.control_period_s);
    if (c.control_period_s > 0.1) throw_invalid("/control/period_s", "must be <= 0.1 s");
    c.forward_speed = positive(k, "/control", "forward_speed", c.forward_speed);
    c.reverse_speed = positive(k, "/control", "reverse_speed", c.reverse_speed);
    c.decel = positive(k, "/control", "decel", c.decel);
    c.safety_decel = positive(k, "/control", "safety_decel", c.safety_decel);
    if (c.safety_decel > 8.0) throw_invalid("/control/safety_decel", "must be <= 8 m/s^2");
    const double prio = get_number_or(k, "realtime_priority", "/control", c.realtime_priority);
    if (prio != std::floor(prio) || prio < 0 || prio > 99)
      throw_invalid("/control/realtime_priority", "must be an integer in [0, 99]");
    c.realtime_priority = static_cast<int>(prio);
  }

  if (!j.contains("vehicle")) throw_invalid("/vehicle", "is required");
  c.vehicle = vehicle_from_json(j.at("vehicle"), "/vehicle");

  if (j.contains("sim")) {
    const json& s = get_object(j, "sim", "");
    check_keys(s, "/sim", {"plant", "initial", "time_scale"});
    if (s.contains("plant")) c.plant = plant_options_from_json(s.at("plant"), "/sim/plant");
    c.sim_time_scale = get_number_or(s, "time_scale", "/sim", c.sim_time_scale);
    if (!(c.sim_time_scale >= 1.0 && c.sim_time_scale <= 50.0))
      throw_invalid("/sim/time_scale", "must be a number in [1, 50]");
    if (s.contains("initial"))
      c.sim_initial = trailer_state_from_json(s.at("initial"), "/sim/initial", c.vehicle);
  }
  // Without sim/initial the simulated truck stands where the first seed scene starts (inside
  // its yard), not at the world origin (a corner of the yard, the rig half outside it).
  const bool sim_initial_given = j.contains("sim") && j.at("sim").contains("initial");
  if (!sim_initial_given && !c.seed_scenarios.empty()) {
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
  c.plant.dt = c.control_period_s;

  if (!j.contains("tokens")) throw_invalid("/tokens", "is required (no token is built in)");
  const json& toks = j.at("tokens");
  if (!toks.is_array() || toks.empty()) throw_invalid("/tokens", "must be a non-empty array");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < toks.size(); ++i) {
    std::string p = pointer_child("/tokens", i);
    ApiToken t;
    t.name = get_string(toks[i], "name", p);
    t.token = get_string(toks[i], "token", p);
    // Plain text, or "sha256:<64 hex>": the SHA-256 of the plain text (`printf %s TOKEN |
    // sha256sum`), so the file does not hold the secret.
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
    c.tokens.push_back(std::move(t));
  }

  if (!j.contains("can")) throw_invalid("/can", "is required");
  const json& can = get_object(j, "can", "");
  check_keys(can, "/can",
             {"transport", "interface", "local", "remote", "feedback_timeout_s", "candump"});
  c.can.transport = get_string(can, "transport", "/can");
  c.can.interface = get_string_or(can, "interface", "/can", "");
  c.can.local = get_string_or(can, "local", "/can", "");
  c.can.remote = get_string_or(can, "remote", "/can", "");
  c.can.feedback_timeout_s = positive(can, "/can", "feedback_timeout_s", c.can.feedback_timeout_s);
  if (c.can.feedback_timeout_s > 0.5)
    throw_invalid("/can/feedback_timeout_s", "must be <= 0.5 s (a stale truck must stop)");
  if (c.can.feedback_timeout_s < 2 * c.control_period_s)
    throw_invalid("/can/feedback_timeout_s", "must be at least two control periods");
  if (can.contains("candump")) {
    if (!can.at("candump").is_boolean()) throw_invalid("/can/candump", "must be true or false");
    c.can.candump = can.at("candump").get<bool>();
  }
  if (c.can.transport == "unix") {
    if (c.can.local.empty()) throw_invalid("/can/local", "is required with transport \"unix\"");
    if (c.can.remote.empty()) throw_invalid("/can/remote", "is required with transport \"unix\"");
    c.can.local = resolve(base, c.can.local);
    c.can.remote = resolve(base, c.can.remote);
    if (c.can.local == c.can.remote) throw_invalid("/can/remote", "must differ from /can/local");
    if (c.can.interface.empty()) c.can.interface = "dpbus0";
  } else if (c.can.transport == "socketcan") {
    if (c.can.interface.empty())
      throw_invalid("/can/interface", "is required with transport \"socketcan\" (e.g. can0)");
  } else if (c.can.transport != "sim") {
    throw_invalid("/can/transport", "must be \"sim\", \"unix\" or \"socketcan\"");
  }
  if (c.can.transport != "sim" && c.sim_time_scale != 1.0)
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
