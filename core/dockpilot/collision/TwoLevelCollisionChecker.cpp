#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {
namespace {

bool finite(const TruckAxleState& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.beta) &&
         std::isfinite(s.delta);
}

void check_motion(const TruckAxleState& a, double ta, const TruckAxleState& b, double tb) {
  if (!finite(a) || !finite(b) || !std::isfinite(ta) || !std::isfinite(tb))
    throw std::invalid_argument("is_motion_valid: states and times must be finite");
  if (tb < ta) throw std::invalid_argument("is_motion_valid: tb must be >= ta");
}

const TwoLevelCollisionCheckerParams& validated(const TwoLevelCollisionCheckerParams& p) {
  if (!std::isfinite(p.motion_resolution) || !(p.motion_resolution > 0.0))
    throw std::invalid_argument("motion_resolution: must be finite and > 0");
  if (p.max_motion_steps < 1) throw std::invalid_argument("max_motion_steps: must be >= 1");
  return p;
}

/// Farthest corner of a footprint from a point `ahead` metres in front of its axle [m].
double reach(const Footprint& f, double ahead) {
  const double front = f.length - f.rear_overhang - ahead;
  const double back = -f.rear_overhang - ahead;
  return std::hypot(std::max(std::abs(front), std::abs(back)), 0.5 * f.width);
}

}  // namespace

TwoLevelCollisionChecker::TwoLevelCollisionChecker(const Scenario& scenario,
                                                   const TwoLevelCollisionCheckerParams& params)
    : params_(validated(params)),
      footprint_(scenario.vehicle),
      environment_(scenario.workspace, scenario.grid, scenario.vehicle, params.environment),
      obstacles_(scenario.obstacles, scenario.dynamic_obstacles, scenario.safety),
      truck_reach_(reach(scenario.vehicle.truck, 0.0)),
      // Trailer points relative to the hitch, which sits L1 ahead of the trailer axle.
      trailer_reach_(reach(scenario.vehicle.trailer, scenario.vehicle.L1)) {}

bool TwoLevelCollisionChecker::pose_collides(const BodyRects& b, bool with_dynamic, double t,
                                             double inflation) const {
  if (environment_.collides(b, inflation)) return true;
  if (obstacles_.static_collides(b, inflation)) return true;
  return with_dynamic && obstacles_.dynamic_collides(b, t, inflation);
}

bool TwoLevelCollisionChecker::is_valid(const TruckAxleState& s) const {
  if (!finite(s)) return false;
  return !pose_collides(footprint_.pose(s), false, 0.0, 0.0);
}

bool TwoLevelCollisionChecker::is_valid_at(const TruckAxleState& s, double t) const {
  if (!finite(s) || !std::isfinite(t)) return false;
  return !pose_collides(footprint_.pose(s), true, t, 0.0);
}

bool TwoLevelCollisionChecker::level1_collides(const TruckAxleState& s) const {
  return !finite(s) || environment_.collides(footprint_.pose(s));
}

bool TwoLevelCollisionChecker::level2_collides(const TruckAxleState& s) const {
  return !finite(s) || obstacles_.static_collides(footprint_.pose(s));
}

bool TwoLevelCollisionChecker::dynamic_collides(const TruckAxleState& s, double t) const {
  return !finite(s) || !std::isfinite(t) || obstacles_.dynamic_collides(footprint_.pose(s), t);
}

double TwoLevelCollisionChecker::static_displacement(const TruckAxleState& a,
                                                    const TruckAxleState& b) const {
  // Along the interpolation, a truck point axle + R(beta) q moves at most |d axle| + |d beta| |q|;
  // a trailer point axle + H u(beta) + R(delta) (q - L1 e_x) at most
  // |d axle| + |H| |d beta| + |d delta| |q - L1 e_x|. Inflation by d/2 adds d/2 to each lever.
  const double half = 0.5 * params_.motion_resolution;
  const double d_axle = std::hypot(b.x - a.x, b.y - a.y);
  const double d_beta = std::abs(wrap_angle(b.beta - a.beta));
  const double d_delta = std::abs(wrap_angle(b.delta - a.delta));
  const double truck = d_axle + d_beta * (truck_reach_ + half);
  const double trailer =
      d_axle + std::abs(footprint_.params().H) * d_beta + d_delta * (trailer_reach_ + half);
  return std::max(truck, trailer);
}

std::int64_t TwoLevelCollisionChecker::motion_steps(const TruckAxleState& a, double ta,
                                                    const TruckAxleState& b, double tb) const {
  check_motion(a, ta, b, tb);
  return steps_for(static_displacement(a, b), ta, tb);
}

std::int64_t TwoLevelCollisionChecker::steps_for(double displacement, double ta, double tb) const {
  const double relative = displacement + obstacles_.max_dynamic_speed() * (tb - ta);
  const double n = std::ceil(relative / params_.motion_resolution);
  if (!(n <= static_cast<double>(params_.max_motion_steps)))
    throw std::invalid_argument("is_motion_valid: motion needs more than max_motion_steps steps");
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(n));
}

bool TwoLevelCollisionChecker::is_motion_valid(const TruckAxleState& a, double ta,
                                               const TruckAxleState& b, double tb) const {
  check_motion(a, ta, b, tb);
  const double displacement = static_displacement(a, b);
  const std::int64_t n = steps_for(displacement, ta, tb);
  const bool with_dynamic = obstacles_.dynamic_count() > 0;
  // One check of the middle pose, grown by half of the motion's largest point displacement
  // plus the sub-steps' own growth (with a sqrt 2 allowance for the square corners of a grown
  // rectangle turning with the body), contains every sub-step's grown footprint: when it is
  // free, so is every sub-step, and the stepwise answer is the same. The planners' steps
  // (0.28 m, 6-10 sub-steps) are mostly in free space, where this saves most of the checks.
  if (!with_dynamic && n >= 3) {
    const double half = 0.5 * params_.motion_resolution;
    const TruckAxleState mid{a.beta + 0.5 * wrap_angle(b.beta - a.beta),
                             a.delta + 0.5 * wrap_angle(b.delta - a.delta), a.x + 0.5 * (b.x - a.x),
                             a.y + 0.5 * (b.y - a.y)};
    const double grown = 0.5 * displacement + std::numbers::sqrt2 * half;
    if (!pose_collides(footprint_.pose(mid), false, 0.0, grown)) return true;
  }
  return is_motion_valid_stepwise(a, ta, b, tb, n);
}

bool TwoLevelCollisionChecker::is_motion_valid_stepwise(const TruckAxleState& a, double ta,
                                                        const TruckAxleState& b, double tb,
                                                        std::int64_t n) const {
  if (n < 1) n = motion_steps(a, ta, b, tb);
  const double half = 0.5 * params_.motion_resolution;
  const double d_beta = wrap_angle(b.beta - a.beta);
  const double d_delta = wrap_angle(b.delta - a.delta);
  const bool with_dynamic = obstacles_.dynamic_count() > 0;
  for (std::int64_t i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n);
    const TruckAxleState s{a.beta + u * d_beta, a.delta + u * d_delta, a.x + u * (b.x - a.x),
                           a.y + u * (b.y - a.y)};
    if (pose_collides(footprint_.pose(s), with_dynamic, ta + u * (tb - ta), half)) return false;
  }
  return true;
}

}  // namespace dockpilot
