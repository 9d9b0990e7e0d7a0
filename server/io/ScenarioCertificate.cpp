#include "io/ScenarioCertificate.hpp"

#include <cmath>

#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "io/PlanningPipeline.hpp"
#include "io/ValidationError.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace dockpilot::io {

namespace {

constexpr double kPosTol = 0.05;  // [m]
constexpr double kYawTol = 0.02;  // [rad]
constexpr double kMaxStep = 0.5;  // [m]
constexpr double kLimitSlack = 1e-9;

/// Rounded so that the stored text is short and the check sees exactly what is stored.
double r6(double v) {
  return std::round(v * 1e6) / 1e6;
}

TruckAxleState truck(const CertificateSample& c) {
  return {c.beta, c.delta, c.x, c.y};
}

double yaw_gap(double a, double b) {
  return std::abs(wrap_angle(a - b));
}

Certificate from_plan(const Plan& plan, const std::string& planner, std::uint64_t seed) {
  Certificate c;
  c.planner = planner;
  c.seed = seed;
  for (const Maneuver& m : plan.maneuvers) {
    CertificateManeuver cm;
    cm.direction = m.direction;
    for (const PlanSample& s : m.samples) {
      cm.samples.push_back({r6(s.x_truck), r6(s.y_truck), r6(wrap_angle(s.beta)),
                            r6(wrap_angle(s.delta)), r6(s.steering)});
    }
    c.maneuvers.push_back(std::move(cm));
  }
  return c;
}

/// The CL-RRT with a generous iteration budget and a start tolerance a quarter of Table 6.3's:
/// the tree ends so near the start that the steering connection (4.5) converges, where the
/// default tolerance leaves residuals it cannot close (issue 13, item 1).
ClRrtParams tight_params() {
  ClRrtParams p;
  p.iterations_per_tree = 4000;
  p.max_trees = 8;
  p.goal_forward = {0.1, 0.04, 0.05};
  p.goal_reverse = {0.15, 0.075, 0.1};
  p.simulation.forward_steering_reserve = 0.0;  // feasibility at full steering authority
  return p;
}

}  // namespace

double Certificate::length() const {
  double L = 0.0;
  for (const auto& m : maneuvers)
    for (std::size_t i = 1; i < m.samples.size(); ++i)
      L += std::hypot(m.samples[i].x - m.samples[i - 1].x, m.samples[i].y - m.samples[i - 1].y);
  return L;
}

CertificateCheck check_certificate(const Scenario& s, const Certificate& c) {
  CertificateCheck out;
  auto fail = [&](const std::string& why) {
    out.ok = false;
    out.reason = why;
    return out;
  };
  const ParkingSlot* slot = find_slot(s, s.target_slot);
  if (slot == nullptr) return fail("no target slot");
  if (c.maneuvers.empty()) return fail("no maneuvers");
  const ExactCollisionReference ref(s);
  const VehicleParams& v = s.vehicle;
  const CertificateSample* prev = nullptr;
  for (std::size_t m = 0; m < c.maneuvers.size(); ++m) {
    const auto& samples = c.maneuvers[m].samples;
    if (samples.size() < 2) return fail("maneuver " + std::to_string(m) + " has < 2 samples");
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const CertificateSample& q = samples[i];
      const std::string at = "maneuver " + std::to_string(m) + " sample " + std::to_string(i);
      if (ref.exact_collides(truck(q))) return fail(at + ": exact collision");
      if (std::abs(q.steering) > v.alpha_max + kLimitSlack) return fail(at + ": steering");
      if (std::abs(hitch_angle(q.beta, q.delta)) > v.gamma_max + kLimitSlack)
        return fail(at + ": hitch angle");
      if (prev != nullptr) {
        const double step = std::hypot(q.x - prev->x, q.y - prev->y);
        const double tol = i == 0 ? kPosTol : kMaxStep;  // i == 0: a junction
        if (step > tol || (i == 0 && (yaw_gap(q.beta, prev->beta) > kYawTol ||
                                      yaw_gap(q.delta, prev->delta) > kYawTol)))
          return fail(at + (i == 0 ? ": junction gap" : ": samples too far apart"));
      }
      prev = &q;
    }
  }
  const TruckAxleState start = to_truck_axle(s.initial, v);
  const CertificateSample& first = c.maneuvers.front().samples.front();
  out.start_error = std::hypot(first.x - start.x, first.y - start.y);
  if (out.start_error > kPosTol || yaw_gap(first.beta, start.beta) > kYawTol ||
      yaw_gap(first.delta, start.delta) > kYawTol)
    return fail("does not start at the scene's start");
  const TrailerAxleState end = to_trailer_axle(truck(c.maneuvers.back().samples.back()), v);
  out.end_error = std::hypot(end.x - slot->pose.x, end.y - slot->pose.y);
  if (out.end_error > kPosTol || yaw_gap(end.beta, slot->pose.yaw) > kYawTol ||
      yaw_gap(end.delta, slot->pose.yaw) > kYawTol)
    return fail("does not end in the slot");
  out.ok = true;
  return out;
}

std::optional<Certificate> certify_scenario(const Scenario& s, const CertifyOptions& o) {
  const TwoLevelCollisionChecker chk(s);
  for (const std::string& name : o.planners) {
    for (int seed = 1; seed <= o.seeds; ++seed) {
      std::unique_ptr<Planner> planner;
      if (name == kTightClRrt) {
        planner = std::make_unique<ClRrtPathPlanner>(tight_params(), 1, 1, kTightClRrt);
      } else {
        PlannerOptions full_authority;
        full_authority.forward_steering_reserve = 0.0;
        planner = make_planner(name, s.vehicle, full_authority);
      }
      PlanningRequest req(s, chk);
      req.seed = static_cast<std::uint64_t>(seed);
      const Plan raw = planner->plan(req);
      if (!raw.solved()) continue;
      const PostProcessed pp = PlanPostProcessor().process(raw, chk, s.initial);
      if (!pp.drivable || !pp.plan.solved()) continue;
      Certificate c = from_plan(pp.plan, name, req.seed);
      if (check_certificate(s, c).ok) return c;
    }
  }
  return std::nullopt;
}

nlohmann::json certificate_to_json(const Certificate& c, const std::string& case_name) {
  nlohmann::json man = nlohmann::json::array();
  std::size_t n = 0;
  for (const auto& m : c.maneuvers) {
    nlohmann::json samples = nlohmann::json::array();
    for (const auto& q : m.samples)
      samples.push_back(nlohmann::json::array({q.x, q.y, q.beta, q.delta, q.steering}));
    n += m.samples.size();
    man.push_back({{"direction", m.direction == Direction::Forward ? "forward" : "reverse"},
                   {"samples", std::move(samples)}});
  }
  return {{"case", case_name},
          {"planner", c.planner},
          {"seed", c.seed},
          {"figures",
           {{"maneuvers", c.maneuvers.size()}, {"samples", n}, {"length_m", r6(c.length())}}},
          {"sample_fields", {"x_truck", "y_truck", "beta", "delta", "steering"}},
          {"maneuvers", std::move(man)}};
}

Certificate certificate_from_json(const nlohmann::json& j) {
  Certificate c;
  try {
    c.planner = j.at("planner").get<std::string>();
    c.seed = j.at("seed").get<std::uint64_t>();
    const auto& man = j.at("maneuvers");
    for (std::size_t m = 0; m < man.size(); ++m) {
      CertificateManeuver cm;
      const std::string d = man[m].at("direction").get<std::string>();
      if (d != "forward" && d != "reverse")
        throw ValidationError("/maneuvers/" + std::to_string(m) + "/direction",
                              "must be forward or reverse");
      cm.direction = d == "forward" ? Direction::Forward : Direction::Reverse;
      for (const auto& q : man[m].at("samples")) {
        if (!q.is_array() || q.size() != 5)
          throw ValidationError("/maneuvers/" + std::to_string(m) + "/samples",
                                "each sample is [x, y, beta, delta, steering]");
        cm.samples.push_back({q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                              q[3].get<double>(), q[4].get<double>()});
      }
      c.maneuvers.push_back(std::move(cm));
    }
  } catch (const nlohmann::json::exception& e) {
    throw ValidationError("", std::string("certificate: ") + e.what());
  }
  return c;
}

}  // namespace dockpilot::io
