#include "io/SelectorJson.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "io/DataDir.hpp"

namespace dockpilot::io {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& p, const std::string& why) {
  throw std::invalid_argument(p + ": " + why);
}

double num(const json& j, const std::string& p, const char* k) {
  if (!j.is_object() || !j.contains(k)) fail(p + "/" + k, "is required");
  const json& v = j.at(k);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    fail(p + "/" + k, "must be a finite number");
  return v.get<double>();
}

Eigen::Vector4d vec4(const json& j, const std::string& p) {
  if (!j.is_array() || j.size() != 4) fail(p, "must be an array of 4 numbers");
  Eigen::Vector4d v;
  for (int i = 0; i < 4; ++i) {
    if (!j[i].is_number()) fail(p + "/" + std::to_string(i), "must be a number");
    v[i] = j[i].get<double>();
  }
  return v;
}

Eigen::Matrix4d mat4(const json& j, const std::string& p) {
  if (!j.is_array() || j.size() != 4) fail(p, "must be a 4x4 array");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) m.row(r) = vec4(j[r], p + "/" + std::to_string(r)).transpose();
  if (!m.isApprox(m.transpose(), 1e-9)) fail(p, "must be symmetric");
  Eigen::LLT<Eigen::Matrix4d> llt(m);
  if (llt.info() != Eigen::Success) fail(p, "must be positive definite");
  return m;
}

json vj(const Eigen::Vector4d& v) {
  return {v[0], v[1], v[2], v[3]};
}
json mj(const Eigen::Matrix4d& m) {
  json a = json::array();
  for (int r = 0; r < 4; ++r) a.push_back(vj(m.row(r).transpose()));
  return a;
}

}  // namespace

json selector_to_json(const SelectorModel& m, const json& provenance) {
  json j = {{"format", "dockpilot-selector"},
            {"version", m.version},
            {"start_mean", vj(m.start_mean)},
            {"start_cov", mj(m.start_cov)},
            {"box_mean", vj(m.box_mean)},
            {"box_cov", mj(m.box_cov)},
            {"tau_s", m.tau_s},
            {"tau_f", m.tau_f},
            {"k_obs", m.k_obs},
            {"mu_threshold", m.mu_threshold},
            {"rho_threshold", m.rho_threshold},
            {"samples", m.samples}};
  if (!provenance.is_null()) j["provenance"] = provenance;
  return j;
}

SelectorModel selector_from_json(const json& j) {
  if (!j.is_object()) fail("", "selector must be an object");
  if (!j.contains("format") || j["format"] != "dockpilot-selector")
    fail("/format", "must be \"dockpilot-selector\"");
  SelectorModel m;
  if (!j.contains("version") || !j["version"].is_number_integer())
    fail("/version", "must be an integer");
  m.version = j["version"].get<int>();
  if (m.version != 1) fail("/version", "unsupported version " + std::to_string(m.version));
  if (!j.contains("start_mean")) fail("/start_mean", "is required");
  m.start_mean = vec4(j["start_mean"], "/start_mean");
  if (!j.contains("start_cov")) fail("/start_cov", "is required");
  m.start_cov = mat4(j["start_cov"], "/start_cov");
  if (!j.contains("box_mean")) fail("/box_mean", "is required");
  m.box_mean = vec4(j["box_mean"], "/box_mean");
  if (!j.contains("box_cov")) fail("/box_cov", "is required");
  m.box_cov = mat4(j["box_cov"], "/box_cov");
  m.tau_s = num(j, "", "tau_s");
  m.tau_f = num(j, "", "tau_f");
  m.k_obs = num(j, "", "k_obs");
  m.mu_threshold = num(j, "", "mu_threshold");
  m.rho_threshold = num(j, "", "rho_threshold");
  if (m.tau_s < 0) fail("/tau_s", "must be >= 0");
  if (m.tau_f < 0) fail("/tau_f", "must be >= 0");
  if (m.k_obs <= 0) fail("/k_obs", "must be > 0");
  if (!j.contains("samples") || !j["samples"].is_number_integer())
    fail("/samples", "must be an integer");
  m.samples = j["samples"].get<int>();
  return m;
}

SelectorModel load_selector_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path.string() + ": cannot open selector file");
  json j;
  try {
    j = json::parse(f);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(path.string() + ": not valid JSON: " + e.what());
  }
  try {
    return selector_from_json(j);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path.string() + ": " + e.what());
  }
}

std::filesystem::path default_selector_path() {
  if (const char* env = std::getenv("DOCKPILOT_SELECTOR")) return env;
  return data_dir() / "data" / "selector_v1.json";
}

}  // namespace dockpilot::io
