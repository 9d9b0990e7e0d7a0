#include "dockpilot/trajectory/BetaSplineSmoother.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dockpilot/planning/HitchAngleSolution.hpp"

namespace dockpilot {

namespace {

struct V2 {
  double x = 0.0, y = 0.0;
};
V2 operator+(V2 a, V2 b) {
  return {a.x + b.x, a.y + b.y};
}
V2 operator-(V2 a, V2 b) {
  return {a.x - b.x, a.y - b.y};
}
V2 operator*(double k, V2 a) {
  return {k * a.x, k * a.y};
}

// Truck-axle point, body heading and curvature at arc length s (linear interpolation of the
// dense samples; the curvature of the nearer sample, so that joints stay sharp).
void truck_at(const Maneuver& m, double s, double& x, double& y, double& beta, double& K) {
  const auto& p = m.samples;
  auto it = std::upper_bound(p.begin(), p.end(), s,
                             [](double v, const PlanSample& q) { return v < q.s; });
  if (it == p.begin()) ++it;
  if (it == p.end()) --it;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = b.s > a.s ? std::clamp((s - a.s) / (b.s - a.s), 0.0, 1.0) : 0.0;
  x = a.x_truck + f * (b.x_truck - a.x_truck);
  y = a.y_truck + f * (b.y_truck - a.y_truck);
  beta = a.beta + f * (b.beta - a.beta);
  K = f < 0.5 ? a.curvature : b.curvature;
}

// Basis of (4.15) and its first two derivatives in u.
void basis(double u, double b[4], double d1[4], double d2[4]) {
  const double u2 = u * u, u3 = u2 * u;
  b[0] = 1.0 / 6.0 - 0.5 * u + 0.5 * u2 - u3 / 6.0;
  b[1] = 2.0 / 3.0 - u2 + 0.5 * u3;
  b[2] = 1.0 / 6.0 + 0.5 * u + 0.5 * u2 - 0.5 * u3;
  b[3] = u3 / 6.0;
  d1[0] = -0.5 + u - 0.5 * u2;
  d1[1] = -2.0 * u + 1.5 * u2;
  d1[2] = 0.5 + u - 1.5 * u2;
  d1[3] = 0.5 * u2;
  d2[0] = 1.0 - u;
  d2[1] = -2.0 + 3.0 * u;
  d2[2] = 1.0 - 3.0 * u;
  d2[3] = u;
}

}  // namespace

const char* to_string(SmoothingStatus s) {
  switch (s) {
    case SmoothingStatus::Smoothed:
      return "smoothed";
    case SmoothingStatus::Repaired:
      return "repaired";
    case SmoothingStatus::Rejected:
      return "rejected";
  }
  return "rejected";
}

BetaSplineSmoother::BetaSplineSmoother(const VehicleParams& vehicle, BetaSplineParams params)
    : vehicle_(vehicle), params_(params) {}

double BetaSplineSmoother::vertex_spacing(const Maneuver& m) const {
  double jump = 0.0;
  for (std::size_t i = 1; i < m.samples.size(); ++i)
    jump = std::max(jump, std::abs(m.samples[i].curvature - m.samples[i - 1].curvature));
  const double v = m.direction == Direction::Forward ? params_.v_forward : params_.v_reverse;
  // delta_3..delta_5 of (4.16): the steering rate needed at speed v on the smoothed jump is
  // about L2 v dK / d (see BetaSplineParams::rate_gain).
  const double d_rate =
      params_.rate_gain * jump * v * vehicle_.L2 / (3.0 * vehicle_.alpha_rate_max);
  return std::clamp(d_rate, params_.min_vertex_spacing, params_.max_vertex_spacing);
}

Maneuver BetaSplineSmoother::smooth(const Maneuver& m, double spacing_scale) const {
  const double L = m.length();
  if (m.samples.size() < 2 || L < 3.0 * params_.sample_spacing) return m;
  const bool fwd = m.direction == Direction::Forward;
  double d = vertex_spacing(m) * spacing_scale;
  int n = std::max(3, static_cast<int>(std::ceil(L / std::max(d, 1e-3))));
  d = L / n;

  // Travel tangent / left normal and travel-frame curvature at both ends.
  auto frame = [&](const PlanSample& p, V2& t, V2& nrm, double& kappa) {
    const double th = fwd ? p.beta : p.beta + std::numbers::pi;
    t = {std::cos(th), std::sin(th)};
    nrm = {-t.y, t.x};
    kappa = fwd ? p.curvature : -p.curvature;  // reversing flips d(heading)/d(travel)
  };
  std::vector<V2> W(static_cast<std::size_t>(n) + 3);  // W[k] = V_{k-1}
  // Interior vertices on the path, moved outwards by K d^2 / 6 along the normal: the spline point
  // (V_-1 + 4 V_0 + V_1) / 6 of vertices on an arc lies that far inside it, so the corrected
  // vertices make the spline pass (to second order) through the path instead of cutting it.
  for (int i = 2; i <= n - 2; ++i) {
    double x, y, b, K;
    truck_at(m, i * d, x, y, b, K);
    const double th = fwd ? b : b + std::numbers::pi;
    const double kap = fwd ? K : -K;
    const V2 nrm{-std::sin(th), std::cos(th)};
    W[static_cast<std::size_t>(i) + 1] = V2{x, y} - (kap * d * d / 6.0) * nrm;
  }
  {
    V2 t, nr;
    double k;
    frame(m.samples.front(), t, nr, k);
    const double e = 0.5 * k * d * d;
    const V2 P0{m.samples.front().x_truck, m.samples.front().y_truck};
    const V2 V0 = P0 - (e / 3.0) * nr;
    W[1] = V0;
    W[0] = V0 - d * t + e * nr;
    W[2] = V0 + d * t + e * nr;
  }
  {
    V2 t, nr;
    double k;
    frame(m.samples.back(), t, nr, k);
    const double e = 0.5 * k * d * d;
    const V2 Pn{m.samples.back().x_truck, m.samples.back().y_truck};
    const V2 Vn = Pn - (e / 3.0) * nr;
    const std::size_t in = static_cast<std::size_t>(n) + 1;
    W[in] = Vn;
    W[in + 1] = Vn + d * t + e * nr;
    W[in - 1] = Vn - d * t + e * nr;
  }

  // Dense evaluation.
  const int per_seg = std::max(2, static_cast<int>(std::ceil(d / params_.sample_spacing)));
  struct Raw {
    V2 p;
    double heading, kappa;
  };
  std::vector<Raw> raw;
  raw.reserve(static_cast<std::size_t>(n * per_seg + 1));
  for (int j = 0; j < n; ++j) {
    for (int q = 0; q < per_seg + (j == n - 1 ? 1 : 0); ++q) {
      const double u = static_cast<double>(q) / per_seg;
      double b[4], d1[4], d2[4];
      basis(u, b, d1, d2);
      V2 P, D1, D2;
      for (int r = 0; r < 4; ++r) {
        const V2& w = W[static_cast<std::size_t>(j + r)];
        P = P + b[r] * w;
        D1 = D1 + d1[r] * w;
        D2 = D2 + d2[r] * w;
      }
      const double sp = std::hypot(D1.x, D1.y);
      const double kap = sp > 1e-12 ? (D1.x * D2.y - D1.y * D2.x) / (sp * sp * sp) : 0.0;
      raw.push_back({P, std::atan2(D1.y, D1.x), kap});
    }
  }
  // Pin the exact end points (the construction gives them up to rounding).
  raw.front().p = {m.samples.front().x_truck, m.samples.front().y_truck};
  raw.back().p = {m.samples.back().x_truck, m.samples.back().y_truck};

  Maneuver out;
  out.direction = m.direction;
  const std::size_t N = raw.size();
  std::vector<double> s(N, 0.0), beta(N), K(N);
  double prev = m.samples.front().beta;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0)
      s[i] = s[i - 1] + std::hypot(raw[i].p.x - raw[i - 1].p.x, raw[i].p.y - raw[i - 1].p.y);
    const double body = fwd ? raw[i].heading : raw[i].heading + std::numbers::pi;
    prev = prev + wrap_angle(body - prev);  // continuous (unwrapped) like the input
    beta[i] = prev;
    K[i] = fwd ? raw[i].kappa : -raw[i].kappa;
  }
  beta.front() = m.samples.front().beta;
  beta.back() += wrap_angle(m.samples.back().beta - beta.back());
  K.front() = m.samples.front().curvature;
  K.back() = m.samples.back().curvature;

  // Hitch angle along the new truck path (see class comment for the anchoring).
  const HitchAngleSolution hitch(vehicle_);
  std::vector<double> gamma(N);
  if (fwd) {
    gamma[0] = m.samples.front().beta - m.samples.front().delta;
    for (std::size_t i = 1; i < N; ++i)
      gamma[i] = hitch.propagate(gamma[i - 1], 0.5 * (K[i] + K[i - 1]), s[i] - s[i - 1]);
  } else {
    gamma[N - 1] = m.samples.back().beta - m.samples.back().delta;
    for (std::size_t i = N - 1; i-- > 0;)
      // Walking the sequence backwards undoes a reverse move: signed travel +ds.
      gamma[i] = hitch.propagate(gamma[i + 1], 0.5 * (K[i] + K[i + 1]), s[i + 1] - s[i]);
  }
  out.samples.reserve(N);
  for (std::size_t i = 0; i < N; ++i) {
    const TruckAxleState st{beta[i], beta[i] - gamma[i], raw[i].p.x, raw[i].p.y};
    out.samples.push_back(make_sample(st, vehicle_, s[i], K[i]));
  }
  return out;
}

SmoothingResult BetaSplineSmoother::smooth(const Plan& plan,
                                           const StateValidityChecker* checker) const {
  SmoothingResult res;
  res.plan = plan;
  const double kmax = vehicle_.max_curvature();
  double scale = 1.0;
  for (int attempt = 0; attempt <= params_.repair_attempts; ++attempt, scale *= 0.5) {
    Plan out = plan;
    for (auto& m : out.maneuvers) m = smooth(m, scale);
    bool ok = true;
    double km = 0.0, junction = 0.0;
    for (const auto& m : out.maneuvers)
      for (const auto& p : m.samples) {
        km = std::max(km, std::abs(p.curvature));
        if (std::abs(wrap_angle(p.beta - p.delta)) > vehicle_.gamma_max) ok = false;
      }
    if (km > kmax * (1.0 + 1e-9)) ok = false;
    for (std::size_t i = 1; i < out.maneuvers.size(); ++i) {
      auto mismatch = [&](const Plan& p) {
        const auto& a = p.maneuvers[i - 1].samples.back();
        const auto& b = p.maneuvers[i].samples.front();
        return std::abs(wrap_angle((a.beta - a.delta) - (b.beta - b.delta)));
      };
      // Only what the smoothing adds counts (an input plan may already carry a mismatch).
      junction = std::max(junction, mismatch(out) - mismatch(plan));
    }
    if (junction > params_.max_junction_hitch_error) ok = false;
    if (ok && checker) {
      for (const auto& m : out.maneuvers) {
        const auto& s = m.samples;
        std::size_t last = 0;
        for (std::size_t i = 1; i < s.size() && ok; ++i) {
          if (s[i].s - s[last].s < params_.check_spacing && i + 1 < s.size()) continue;
          ++res.collision_checks;
          if (!checker->is_motion_valid(s[last].truck_state(), s[last].t, s[i].truck_state(),
                                        s[i].t))
            ok = false;
          last = i;
        }
        if (!ok) break;
      }
    }
    res.max_curvature = km;
    res.max_junction_hitch_error = junction;
    if (ok) {
      res.status = attempt == 0 ? SmoothingStatus::Smoothed : SmoothingStatus::Repaired;
      res.plan = std::move(out);
      res.spacing_scale = scale;
      res.max_curvature = km;
      res.max_junction_hitch_error = junction;
      return res;
    }
  }
  res.status = SmoothingStatus::Rejected;
  return res;
}

}  // namespace dockpilot
