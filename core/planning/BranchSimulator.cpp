#include "planning/BranchSimulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dockpilot {
namespace {

struct GuideSample {
  double x, y, heading, s;
};

// The guide sampled as a polyline. Projection is local (a window ahead of the previous foot
// point), so a guide that loops back near itself never makes the guidance point jump.
class GuidePolyline {
 public:
  GuidePolyline(const BranchGuide& g, double ds) {
    double x = g.start.x, y = g.start.y, h = g.start.yaw, s = 0.0;
    pts_.push_back({x, y, h, s});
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
        pts_.push_back({x, y, h, s});
      }
    };
    for (const CurvaturePiece& p : g.pieces) run(p.curvature, p.length);
    end_s_ = s;
    run(0.0, g.extension);
  }

  double end_s() const { return end_s_; }

  // Foot-point arc length of (px, py), searched in [hint - 1, hint + window].
  double project(double px, double py, double hint, double window) {
    double best_d2 = 1e300, best_s = hint;
    const std::size_t n = pts_.size();
    std::size_t i = seg_;
    while (i > 0 && pts_[i].s > hint - 1.0) --i;
    for (; i + 1 < n && pts_[i].s <= hint + window; ++i) {
      const GuideSample& a = pts_[i];
      const GuideSample& b = pts_[i + 1];
      const double ex = b.x - a.x, ey = b.y - a.y;
      const double l2 = ex * ex + ey * ey;
      double u = l2 > 0.0 ? ((px - a.x) * ex + (py - a.y) * ey) / l2 : 0.0;
      u = std::clamp(u, 0.0, 1.0);
      const double fx = a.x + u * ex - px, fy = a.y + u * ey - py;
      const double d2 = fx * fx + fy * fy;
      if (d2 < best_d2) {
        best_d2 = d2;
        best_s = a.s + u * (b.s - a.s);
        seg_ = i;
      }
    }
    return best_s;
  }

  // Point at arc length s, extrapolated along the last heading beyond the polyline.
  void at(double s, double& x, double& y) const {
    if (s >= pts_.back().s) {
      const GuideSample& e = pts_.back();
      x = e.x + (s - e.s) * std::cos(e.heading);
      y = e.y + (s - e.s) * std::sin(e.heading);
      return;
    }
    const double ds = pts_.size() > 1 ? pts_[1].s - pts_[0].s : 1.0;
    std::size_t i = std::min(pts_.size() - 2, static_cast<std::size_t>(std::max(0.0, s) / ds));
    while (i + 2 < pts_.size() && pts_[i + 1].s < s) ++i;
    while (i > 0 && pts_[i].s > s) --i;
    const GuideSample& a = pts_[i];
    const GuideSample& b = pts_[i + 1];
    const double u = std::clamp((s - a.s) / std::max(1e-12, b.s - a.s), 0.0, 1.0);
    x = a.x + u * (b.x - a.x);
    y = a.y + u * (b.y - a.y);
  }

 private:
  std::vector<GuideSample> pts_;
  double end_s_ = 0.0;
  std::size_t seg_ = 0;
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
  const double ld = fwd ? params_.lookahead_forward : params_.lookahead_reverse;
  const double max_rate_step = vp.alpha_rate_max * dt;

  GuidePolyline path(guide, params_.guide_sample_step);
  BranchOutcome out;
  TruckAxleState s = start;
  double alpha = std::clamp(steering0, -vp.alpha_max, vp.alpha_max);
  out.states.push_back(s);
  out.steering.push_back(alpha);
  double foot_s = 0.0;
  const int max_steps = static_cast<int>(std::ceil(max_time / dt - 1e-9));
  for (int k = 0; k < max_steps; ++k) {
    const Pose2 g = guidance_pose(s, vp, dir);
    foot_s = path.project(g.x, g.y, foot_s, 3.0 * std::abs(v) * dt + 2.0);
    if (foot_s >= path.end_s()) {
      out.end = BranchOutcome::End::Completed;
      return out;
    }
    double tx = 0.0, ty = 0.0;
    path.at(foot_s + ld, tx, ty);
    const double dist = std::max(1e-6, std::hypot(tx - g.x, ty - g.y));
    const double theta = std::atan2(ty - g.y, tx - g.x) - g.yaw;
    const double kappa = 2.0 * std::sin(theta) / dist;  // pure-pursuit curvature of the guided body
    double alpha_cmd = 0.0;
    if (fwd) {
      alpha_cmd = std::atan(vp.L2 * kappa);
    } else {
      // Reverse: at steady state the trailer's curvature along travel is -K (both bodies turn at
      // the same yaw rate), so the hitch reference is the equilibrium hitch of K = -kappa.
      double g_ref = model_.equilibrium_hitch(-kappa);
      if (std::isnan(g_ref))
        g_ref = kappa < 0.0 ? params_.max_hitch_reference : -params_.max_hitch_reference;
      g_ref = std::clamp(g_ref, -params_.max_hitch_reference, params_.max_hitch_reference);
      const double gamma = hitch_angle(s.beta, s.delta);
      alpha_cmd = model_.equilibrium_steering(g_ref) + params_.hitch_gain * (gamma - g_ref);
    }
    alpha_cmd = std::clamp(alpha_cmd, -vp.alpha_max, vp.alpha_max);
    alpha = std::clamp(alpha_cmd, alpha - max_rate_step, alpha + max_rate_step);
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
