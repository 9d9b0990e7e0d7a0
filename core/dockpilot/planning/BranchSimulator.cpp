#include "dockpilot/planning/BranchSimulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"

namespace dockpilot {
namespace {

struct GuideSample {
  double x, y, heading, s, curvature;
};

// The guide sampled as a polyline, handed to the controllers as their ReferencePath.
class GuidePolyline {
 public:
  GuidePolyline(const BranchGuide& g, double ds) {
    double x = g.start.x, y = g.start.y, h = g.start.yaw, s = 0.0;
    pts_.push_back({x, y, h, s, g.pieces.empty() ? 0.0 : g.pieces.front().curvature});
    auto run = [&](double k, double len) {
      if (len <= 0.0) return;
      const int n = std::max(1, static_cast<int>(std::ceil(len / ds)));
      const double step = len / n;
      for (int i = 0; i < n; ++i) {
        const double dh = k * step;
        const double half = 0.5 * dh;
        const double sinc = std::abs(half) < 1e-9 ? 1.0 : std::sin(half) / half;
        x += step * sinc * std::cos(h + half);
        y += step * sinc * std::sin(h + half);
        h += dh;
        s += step;
        pts_.push_back({x, y, h, s, k});
      }
    };
    for (const CurvaturePiece& p : g.pieces) run(p.curvature, p.length);
    end_s_ = s;
    run(0.0, g.extension);
  }

  double end_s() const { return end_s_; }

  ReferencePath reference() const {
    std::vector<PathSample> v;
    v.reserve(pts_.size());
    for (const GuideSample& p : pts_) v.push_back({p.x, p.y, p.heading, p.curvature, p.s});
    return ReferencePath(std::move(v));
  }

 private:
  std::vector<GuideSample> pts_;
  double end_s_ = 0.0;
};

}  // namespace

double BranchGuide::length() const {
  double l = 0.0;
  for (const CurvaturePiece& p : pieces) l += p.length;
  return l;
}

Pose2 guidance_pose(const TruckAxleState& s, const VehicleParams& p, Direction dir) {
  if (dir == Direction::Forward) return {s.x, s.y, s.beta};
  const TrailerAxleState t = to_trailer_axle(s, p);
  return {t.x, t.y, wrap_angle(t.delta + std::numbers::pi)};
}

BranchSimulator::BranchSimulator(const VehicleParams& vehicle, const BranchSimulatorParams& params)
    : model_(vehicle), params_(params) {}

BranchOutcome BranchSimulator::simulate(const TruckAxleState& start, double steering0,
                                        Direction dir, const BranchGuide& guide, double max_time,
                                        const StepCheck& check) const {
  const VehicleParams& vp = model_.params();
  const bool fwd = dir == Direction::Forward;
  const double v = speed(dir);
  const double dt = fwd ? params_.dt_forward : params_.dt_reverse;

  GuidePolyline path(guide, params_.guide_sample_step);
  BranchOutcome out;
  TruckAxleState s = start;
  const double alpha_limit =
      fwd ? std::max(0.0, vp.alpha_max - params_.forward_steering_reserve) : vp.alpha_max;
  double alpha = std::clamp(steering0, -vp.alpha_max, vp.alpha_max);
  out.states.push_back(s);
  out.steering.push_back(alpha);
  const int max_steps = static_cast<int>(std::ceil(max_time / dt - 1e-9));
  // The product's path-following controllers (core/control), run at the planner's step.
  const ReferencePath ref = path.reference();
  ForwardPurePursuit fwd_ctl(vp);
  ReversePurePursuitLq rev_ctl(vp);
  PathFollowingController& ctl = fwd ? static_cast<PathFollowingController&>(fwd_ctl) : rev_ctl;
  ctl.reset(ref, alpha, 0.0);
  const double end_s = path.end_s();
  for (int k = 0; k < max_steps; ++k) {
    const ControlOutput c = ctl.update({s, alpha, v, dt});
    if (c.s >= end_s) {
      out.end = BranchOutcome::End::Completed;
      return out;
    }
    alpha = std::clamp(c.steering, -alpha_limit, alpha_limit);
    const TruckAxleState next = model_.step(s, v, alpha, dt, 2);
    if (std::abs(hitch_angle(next.beta, next.delta)) > vp.gamma_max) {
      out.end = BranchOutcome::End::Jackknife;
      return out;
    }
    if (check && !check(s, next)) {
      out.end = BranchOutcome::End::Rejected;
      return out;
    }
    s = next;
    out.states.push_back(s);
    out.steering.push_back(alpha);
    out.length += std::abs(v) * dt;
    out.time += dt;
  }
  out.end = BranchOutcome::End::TimeUp;
  return out;
}

}  // namespace dockpilot
