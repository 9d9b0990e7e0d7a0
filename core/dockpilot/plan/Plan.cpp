#include "dockpilot/plan/Plan.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {

PlanSample make_sample(const TruckAxleState& s, const VehicleParams& p, double arc,
                       double curvature) {
  const TrailerAxleState tr = to_trailer_axle(s, p);
  PlanSample out;
  out.s = arc;
  out.x_truck = s.x;
  out.y_truck = s.y;
  out.x_trailer = tr.x;
  out.y_trailer = tr.y;
  out.beta = s.beta;
  out.delta = s.delta;
  out.curvature = curvature;
  out.steering = std::atan(curvature * p.L2);
  return out;
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved:
      return "solved";
    case PlanStatus::StartInCollision:
      return "start_in_collision";
    case PlanStatus::GoalInCollision:
      return "goal_in_collision";
    case PlanStatus::NoEscape:
      return "no_escape";
    case PlanStatus::NoSolution:
      return "no_solution";
    case PlanStatus::TimeBudgetSpent:
      return "time_budget_spent";
    case PlanStatus::Cancelled:
      return "cancelled";
    case PlanStatus::NotSelected:
      return "not_selected";
    case PlanStatus::InvalidInput:
      return "invalid_input";
  }
  return "invalid_input";
}

double Plan::path_cost() const {
  double len = 0.0;
  for (const auto& m : maneuvers) len += m.length() * (m.direction == Direction::Reverse ? 2.0 : 1.0);
  const double changes = maneuvers.empty() ? 0.0 : static_cast<double>(maneuvers.size() - 1);
  return len + 5.0 * changes;
}

std::size_t Plan::sample_count() const {
  std::size_t n = 0;
  for (const auto& m : maneuvers) n += m.samples.size();
  return n;
}

namespace {
ReferencePath path_through(const std::vector<PlanSample>& samples, Direction direction);
}  // namespace

ReferencePath reference_path(const Maneuver& m) { return path_through(m.samples, m.direction); }

ReferencePath controller_path(const Maneuver& m) {
  return path_through(m.reference.empty() ? m.samples : m.reference, m.direction);
}

namespace {
ReferencePath path_through(const std::vector<PlanSample>& samples, Direction direction) {
  const bool fwd = direction == Direction::Forward;
  std::vector<PathSample> out;
  out.reserve(samples.size());
  double s = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const PlanSample& p = samples[i];
    PathSample q;
    q.x = fwd ? p.x_truck : p.x_trailer;
    q.y = fwd ? p.y_truck : p.y_trailer;
    if (!out.empty()) {
      const double d = std::hypot(q.x - out.back().x, q.y - out.back().y);
      if (d < 1e-6) continue;
      s += d;
    }
    q.s = s;
    if (fwd) {
      q.heading = p.beta;
      q.curvature = p.curvature;  // d(beta)/ds along forward travel
    } else {
      // Travel heading of the trailer axle when reversing is delta + pi. Its curvature along the
      // travel direction follows from (3.1): d(delta)/dt / |trailer axle speed| with v < 0,
      // kappa_t = -(sin g + K H cos g) / (L1 (cos g - K H sin g)). L1 and H are not stored per
      // sample, so the curvature is differentiated from the headings below.
      q.heading = wrap_angle(p.delta + std::numbers::pi);
      q.curvature = 0.0;
    }
    out.push_back(q);
  }
  if (out.size() < 2)
    throw std::invalid_argument("reference_path: maneuver has < 2 distinct points");
  if (!fwd) {
    // Central differences of the unwrapped heading over arc length.
    const std::size_t n = out.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = i == 0 ? 0 : i - 1;
      const std::size_t b = i + 1 == n ? n - 1 : i + 1;
      const double dh = wrap_angle(out[b].heading - out[a].heading);
      const double ds = out[b].s - out[a].s;
      out[i].curvature = ds > 1e-9 ? dh / ds : 0.0;
    }
  }
  return ReferencePath(std::move(out));
}
}  // namespace

}  // namespace dockpilot
