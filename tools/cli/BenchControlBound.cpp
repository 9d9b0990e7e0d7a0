// Open-loop convergence bound of the figure-eight reverse starts (see BenchControlBound.hpp).
#include "BenchControlBound.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include "dockpilot/control/PathFollowingMetrics.hpp"
#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot::cli {
namespace {

// Last time |e_lat| >= band over the horizon, plus a penalty (10 s per unit) for ending off the
// equilibrium or for a jackknife, so infeasible sequences always rank behind feasible ones.
double judge(const VehicleParams& p, const KinematicModel& model, const ReferencePath& path,
             const TruckAxleState& start, const std::vector<double>& rate,
             const OpenLoopBoundSetup& o, double initial_steering, bool* feasible) {
  TruckAxleState s = start;
  double alpha = initial_steering, last_bad = 0.0, penalty = 0.0;
  const int n = static_cast<int>(std::lround(o.horizon / o.dt));
  std::optional<double> hint;
  PathProjection pr;
  double gamma = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double t = k * o.dt;
    const TrailerAxleState tr = to_trailer_axle(s, p);
    pr = hint ? path.project(tr.x, tr.y, *hint, 2.0, 2.0) : path.project_global(tr.x, tr.y);
    hint = pr.s;
    gamma = wrap_angle(s.beta - s.delta);
    if (std::abs(gamma) > p.gamma_max) {
      penalty += 100.0 + 10.0 * (o.horizon - t);
      break;
    }
    if (std::abs(pr.lateral_error) >= o.band) last_bad = t;
    if (k == n) break;
    const std::size_t i = std::min(rate.size() - 1, static_cast<std::size_t>(t / o.segment));
    const double next =
        std::clamp(alpha + rate[i] * p.alpha_rate_max * o.dt, -p.alpha_max, p.alpha_max);
    s = model.step(s, o.speed, 0.5 * (alpha + next), o.dt);
    alpha = next;
  }
  const TrailerAxleState tr = to_trailer_axle(s, p);
  const Direction dir = o.speed < 0.0 ? Direction::Reverse : Direction::Forward;
  const ReferenceAttitude ref = reference_attitude(pr.foot, dir, p);
  const double travel = dir == Direction::Reverse ? tr.delta + std::numbers::pi : tr.delta;
  const double psi = wrap_angle(travel - pr.foot.heading);
  penalty += 20.0 * std::max(0.0, std::abs(pr.lateral_error) - 0.03) +
             50.0 * std::max(0.0, std::abs(psi) - 0.01) +
             20.0 * std::max(0.0, std::abs(gamma - ref.gamma) - 0.03) +
             5.0 * std::max(0.0, std::abs(alpha - model.equilibrium_steering(ref.gamma)) - 0.05);
  *feasible = penalty == 0.0;
  return last_bad + 10.0 * penalty;
}

}  // namespace

OpenLoopBoundResult open_loop_convergence_bound(const VehicleParams& vehicle,
                                                const ReferencePath& path,
                                                const TruckAxleState& start,
                                                const std::vector<double>& seed_steering,
                                                const OpenLoopBoundSetup& o) {
  const KinematicModel model(vehicle);
  const std::size_t nseg = static_cast<std::size_t>(std::lround(o.horizon / o.segment));
  // Seed: the rates that reproduce the recorded steering at the segment boundaries.
  std::vector<double> best(nseg, 0.0);
  for (std::size_t i = 0; i < nseg && i + 1 < seed_steering.size(); ++i) {
    best[i] =
        std::clamp((seed_steering[i + 1] - seed_steering[i]) / (o.segment * vehicle.alpha_rate_max),
                   -1.0, 1.0);
  }
  const double alpha0 = seed_steering.empty() ? 0.0 : seed_steering.front();
  bool feasible = false;
  OpenLoopBoundResult r;
  double best_f = judge(vehicle, model, path, start, best, o, alpha0, &feasible);
  r.seed_t_converge = feasible ? best_f : -1.0;
  bool best_feasible = feasible;
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int restart = 0; restart < o.restarts; ++restart) {
    std::vector<double> x = best;
    if (restart > 0) {
      for (double& v : x) v = std::clamp(v + 0.4 * normal(rng), -1.0, 1.0);
    }
    double fx = judge(vehicle, model, path, start, x, o, alpha0, &feasible);
    bool fx_feasible = feasible;
    double sigma = 0.5;
    for (int it = 0; it < o.iterations; ++it) {
      std::vector<double> y = x;
      if (it % 3 == 0) {
        for (double& v : y) v = std::clamp(v + sigma * normal(rng), -1.0, 1.0);
      } else {
        // A block of up to 6 segments moved together: bang-bang arcs need coherent changes.
        const std::size_t k = rng() % nseg, w = 1 + rng() % 6;
        const double d = 2.0 * sigma * normal(rng);
        for (std::size_t j = k; j < std::min(nseg, k + w); ++j)
          y[j] = std::clamp(y[j] + d, -1.0, 1.0);
      }
      const double fy = judge(vehicle, model, path, start, y, o, alpha0, &feasible);
      if (fy <= fx) {
        x = std::move(y);
        fx = fy;
        fx_feasible = feasible;
        sigma = std::min(1.0, sigma * 1.05);
      } else {
        sigma = std::max(0.01, sigma * 0.995);
      }
    }
    if (fx < best_f) {
      best_f = fx;
      best = x;
      best_feasible = fx_feasible;
    }
  }
  r.t_converge = best_feasible ? best_f : -1.0;
  return r;
}

}  // namespace dockpilot::cli
