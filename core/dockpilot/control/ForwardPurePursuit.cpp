#include "dockpilot/control/ForwardPurePursuit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dockpilot {

ForwardPurePursuit::ForwardPurePursuit(const VehicleParams& vehicle,
                                       const ForwardPurePursuitParams& params)
    : PathFollowingController(vehicle), params_(params) {
  if (!(params.L_l > 0.0)) throw std::invalid_argument("ForwardPurePursuit: L_l must be > 0");
  if (!(params.L_u >= params.L_l)) {
    throw std::invalid_argument("ForwardPurePursuit: L_u must be >= L_l");
  }
  if (!(params.area_factor_min <= params.area_factor_max)) {
    throw std::invalid_argument("ForwardPurePursuit: area_factor_min must be <= area_factor_max");
  }
}

double ForwardPurePursuit::lombard_area(double x, double y, double heading, double kappa,
                                        double s_foot, const PathSample& goal) const {
  constexpr int kN = 8;  // points per boundary: the area enters through a clamped gain only
  std::array<double, 2 * kN + 4> px{}, py{};
  int n = 0;
  // The arc from the guidance point to the goal, parametrised by its chord angle.
  const double gx = goal.x - x, gy = goal.y - y;
  const double chord = std::sqrt(gx * gx + gy * gy);
  const double c = std::cos(heading), s = std::sin(heading);
  // Arc length to the goal: chord = 2 sin(kappa l / 2) / kappa.
  const double half = 0.5 * kappa * chord;
  const double len =
      std::abs(half) < 1e-9 ? chord : 2.0 * std::asin(std::clamp(half, -1.0, 1.0)) / kappa;
  // Points at equal arc steps: (sin h, 1 - cos h) / kappa in the body frame, the rotation by the
  // step angle applied by recurrence (two trig calls instead of 2 (kN + 1)).
  const double dh = kappa * len / kN;
  const double cd = std::cos(dh), sd = std::sin(dh);
  double ch = 1.0, sh = 0.0;
  for (int i = 0; i <= kN; ++i) {
    double fx, fy;  // in the body frame
    if (std::abs(kappa * len) < 1e-6) {
      const double l = len * i / kN;
      fx = l;
      fy = 0.5 * kappa * l * l;
    } else {
      fx = sh / kappa;
      fy = (1.0 - ch) / kappa;
    }
    px[n] = x + c * fx - s * fy;
    py[n] = y + s * fx + c * fy;
    ++n;
    const double cn = ch * cd - sh * sd;
    sh = sh * cd + ch * sd;
    ch = cn;
  }
  // Back along the path from the goal to the foot point, on the path's own samples (no
  // interpolation: the goal and foot points themselves close the polygon).
  const auto& smp = path().samples();
  const std::size_t i0 = path().segment_index(s_foot) + 1;
  const std::size_t i1 = path().segment_index(goal.s);
  double kappa_mean = goal.curvature;
  int nk = 1;
  px[n] = goal.x;
  py[n] = goal.y;
  ++n;
  if (i1 >= i0) {
    const std::size_t stride = std::max<std::size_t>(1, (i1 - i0) / (kN - 1) + 1);
    for (std::size_t i = i1 + 1; i-- > i0 && n < static_cast<int>(px.size()) - 1;) {
      if ((i1 - i) % stride != 0) continue;
      px[n] = smp[i].x;
      py[n] = smp[i].y;
      kappa_mean += smp[i].curvature;
      ++nk;
      ++n;
    }
  }
  kappa_mean /= nk;
  double a2 = 0.0;  // twice the signed (CCW > 0) shoelace area
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a2 += px[i] * py[j] - px[j] * py[i];
  }
  // Forward along the arc, back along the path: clockwise (area < 0) when the arc is left of the
  // path. Inner side of a left bend is the left, so S = -area * side(kappa_path).
  const double side = std::clamp(kappa_mean * 100.0, -1.0, 1.0);  // full weight for R < 100 m
  return -0.5 * a2 * side;
}

void ForwardPurePursuit::compute(const ControlInput& in, const Point2& g,
                                 const PathProjection& proj, ControlOutput& out) {
  const VehicleParams& p = vehicle_;
  const double Ld = scheduled_lookahead(in.v, proj.lateral_error, params_.k_v, params_.k_e,
                                        params_.L_l, params_.L_u);
  out.lookahead = Ld;
  const PathSample goal = path().lookahead_point(g.x, g.y, proj.s, Ld);
  const double gx = goal.x - g.x, gy = goal.y - g.y;
  const double dist = std::max(std::sqrt(gx * gx + gy * gy), 1e-6);
  // (5.2) look-ahead heading error; beyond +-90 deg the goal is behind: turn at the limit.
  double theta_h = wrap_pi(std::atan2(gy, gx) - in.measured.beta);
  theta_h = latch_turn(theta_h);
  // The goal is at distance Ld except when the guidance point is farther than Ld from the path;
  // the arc through the actual goal keeps the geometry exact.
  const double kappa_pp = 2.0 * std::sin(theta_h) / std::max(dist, Ld);
  // (5.4) area term.
  double factor = 1.0;
  if (params_.k_s != 0.0) {
    const double S = lombard_area(g.x, g.y, in.measured.beta, kappa_pp, proj.s, goal);
    factor = std::clamp(1.0 - params_.k_s * S / (Ld * Ld), params_.area_factor_min,
                        params_.area_factor_max);
  }
  double K = factor * kappa_pp;

  // Hitch guard (see params): gamma_dot / v = K c - sin(gamma) / L1, c = 1 - H cos(gamma) / L1.
  const double gamma = out.gamma;
  const double glim = params_.guard_fraction * p.gamma_max;
  const double cg = 1.0 - p.H * std::cos(gamma) / p.L1;
  if (cg > 0.0) {
    const double base = std::sin(gamma) / p.L1;
    const double k_hi = (base + params_.guard_rate * (glim - gamma)) / cg;
    const double k_lo = (base - params_.guard_rate * (glim + gamma)) / cg;
    K = k_lo <= k_hi ? std::clamp(K, k_lo, k_hi) : 0.5 * (k_lo + k_hi);
  }
  out.desired = std::atan(p.L2 * K);
}

}  // namespace dockpilot
