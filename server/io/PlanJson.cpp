#include "io/PlanJson.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "io/ValidationError.hpp"

namespace dockpilot::io {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& pointer, const std::string& why) {
  throw ValidationError(pointer, why);
}

const json& member(const json& j, const std::string& pointer, const char* key) {
  if (!j.is_object()) fail(pointer, "must be an object");
  auto it = j.find(key);
  if (it == j.end()) fail(pointer + "/" + key, "is required");
  return *it;
}

double number(const json& j, const std::string& pointer, const char* key) {
  const json& v = member(j, pointer, key);
  if (!v.is_number()) fail(pointer + "/" + key, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(pointer + "/" + key, "must be finite");
  return d;
}

}  // namespace

PlanStatus plan_status_from_string(const std::string& s, const std::string& pointer) {
  for (PlanStatus st :
       {PlanStatus::Solved, PlanStatus::StartInCollision, PlanStatus::GoalInCollision,
        PlanStatus::NoEscape, PlanStatus::NoSolution, PlanStatus::TimeBudgetSpent,
        PlanStatus::Cancelled, PlanStatus::NotSelected, PlanStatus::InvalidInput})
    if (s == to_string(st)) return st;
  fail(pointer, "unknown status '" + s + "'");
}

json sample_to_json(const PlanSample& s) {
  return {{"s", s.s},
          {"t", s.t},
          {"x_truck", s.x_truck},
          {"y_truck", s.y_truck},
          {"x_trailer", s.x_trailer},
          {"y_trailer", s.y_trailer},
          {"beta", s.beta},
          {"delta", s.delta},
          {"curvature", s.curvature},
          {"steering", s.steering},
          {"v", s.v}};
}

json plan_to_json(const Plan& plan) {
  json j;
  j["planner"] = plan.planner;
  j["status"] = to_string(plan.status);
  const PlanStats& st = plan.stats;
  j["stats"] = {{"iterations", st.iterations},
                {"evaluations", st.evaluations},
                {"collision_checks", st.collision_checks},
                {"nodes", st.nodes},
                {"cost", st.cost},
                {"final_error", st.final_error},
                {"planning_ms", st.planning_ms},
                {"mu_l", std::isfinite(st.mu_l) ? json(st.mu_l) : json(nullptr)},
                {"rho_obs", std::isfinite(st.rho_obs) ? json(st.rho_obs) : json(nullptr)},
                {"iam_chosen", st.iam_chosen}};
  j["vehicle"] = vehicle_to_json(plan.vehicle);
  json ms = json::array();
  for (const auto& m : plan.maneuvers) {
    json samples = json::array();
    for (const auto& s : m.samples) samples.push_back(sample_to_json(s));
    json mj = {{"direction", m.direction == Direction::Forward ? "forward" : "reverse"},
               {"samples", std::move(samples)}};
    if (!m.reference.empty()) {
      json ref = json::array();
      for (const auto& s : m.reference) ref.push_back(sample_to_json(s));
      mj["reference"] = std::move(ref);
    }
    ms.push_back(std::move(mj));
  }
  j["maneuvers"] = std::move(ms);
  return j;
}

Plan plan_from_json(const json& j) {
  if (!j.is_object()) fail("", "plan must be an object");
  Plan p;
  const json& planner = member(j, "", "planner");
  if (!planner.is_string()) fail("/planner", "must be a string");
  p.planner = planner.get<std::string>();
  const json& status = member(j, "", "status");
  if (!status.is_string()) fail("/status", "must be a string");
  p.status = plan_status_from_string(status.get<std::string>());
  const json& st = member(j, "", "stats");
  if (!st.is_object()) fail("/stats", "must be an object");
  auto int_field = [&](const char* k) {
    const json& v = member(st, "/stats", k);
    if (!v.is_number_integer()) fail(std::string("/stats/") + k, "must be an integer");
    return v.get<int>();
  };
  auto opt_number = [&](const char* k) {
    const json& v = member(st, "/stats", k);
    if (v.is_null()) return std::nan("");
    if (!v.is_number()) fail(std::string("/stats/") + k, "must be a number or null");
    return v.get<double>();
  };
  p.stats.iterations = int_field("iterations");
  p.stats.evaluations = int_field("evaluations");
  p.stats.collision_checks = int_field("collision_checks");
  p.stats.nodes = int_field("nodes");
  p.stats.cost = number(st, "/stats", "cost");
  p.stats.final_error = number(st, "/stats", "final_error");
  p.stats.planning_ms = number(st, "/stats", "planning_ms");
  p.stats.mu_l = opt_number("mu_l");
  p.stats.rho_obs = opt_number("rho_obs");
  const json& chosen = member(st, "/stats", "iam_chosen");
  if (!chosen.is_boolean()) fail("/stats/iam_chosen", "must be a boolean");
  p.stats.iam_chosen = chosen.get<bool>();
  p.vehicle = vehicle_from_json(member(j, "", "vehicle"), "/vehicle");
  const json& ms = member(j, "", "maneuvers");
  if (!ms.is_array()) fail("/maneuvers", "must be an array");
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const std::string mp = "/maneuvers/" + std::to_string(i);
    const json& mj = ms[i];
    Maneuver m;
    const json& dir = member(mj, mp, "direction");
    if (dir == "forward")
      m.direction = Direction::Forward;
    else if (dir == "reverse")
      m.direction = Direction::Reverse;
    else
      fail(mp + "/direction", "must be \"forward\" or \"reverse\"");
    auto read_samples = [&](const json& ss, const std::string& at) {
      if (!ss.is_array()) fail(at, "must be an array");
      if (ss.size() < 2) fail(at, "must hold at least 2 samples");
      std::vector<PlanSample> out;
      out.reserve(ss.size());
      for (std::size_t k = 0; k < ss.size(); ++k) {
        const std::string sp = at + "/" + std::to_string(k);
        const json& sj = ss[k];
        PlanSample s;
        s.s = number(sj, sp, "s");
        s.t = number(sj, sp, "t");
        s.x_truck = number(sj, sp, "x_truck");
        s.y_truck = number(sj, sp, "y_truck");
        s.x_trailer = number(sj, sp, "x_trailer");
        s.y_trailer = number(sj, sp, "y_trailer");
        s.beta = number(sj, sp, "beta");
        s.delta = number(sj, sp, "delta");
        s.curvature = number(sj, sp, "curvature");
        s.steering = number(sj, sp, "steering");
        s.v = number(sj, sp, "v");
        if (!out.empty() && s.s < out.back().s)
          fail(sp + "/s", "must not decrease along a maneuver");
        out.push_back(s);
      }
      return out;
    };
    m.samples = read_samples(member(mj, mp, "samples"), mp + "/samples");
    if (mj.is_object() && mj.contains("reference"))
      m.reference = read_samples(mj.at("reference"), mp + "/reference");
    p.maneuvers.push_back(std::move(m));
  }
  return p;
}

}  // namespace dockpilot::io
