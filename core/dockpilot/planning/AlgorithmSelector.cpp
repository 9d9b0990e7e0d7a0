#include "dockpilot/planning/AlgorithmSelector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {

namespace {

double halton(int i, int base) {
  double f = 1.0, r = 0.0;
  while (i > 0) {
    f /= base;
    r += f * (i % base);
    i /= base;
  }
  return r;
}

// Inverse standard normal CDF (Acklam's rational approximation, |error| < 1.2e-9).
double inv_norm(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double pl = 0.02425;
  if (p < pl) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - pl) return -inv_norm(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

Point2 to_world(const ParkingSlot& s, double x, double y) {
  const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
  return {s.pose.x + c * x - sn * y, s.pose.y + sn * x + c * y};
}

}  // namespace

Eigen::Vector4d AlgorithmSelector::relative_start(const TrailerAxleState& start,
                                                  const ParkingSlot& slot) {
  const double c = std::cos(slot.pose.yaw), s = std::sin(slot.pose.yaw);
  const double dx = start.x - slot.pose.x, dy = start.y - slot.pose.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(start.beta - slot.pose.yaw),
          wrap_angle(start.delta - slot.pose.yaw)};
}

void AlgorithmSelector::fit(const std::vector<Eigen::Vector4d>& samples, Eigen::Vector4d& mean,
                            Eigen::Matrix4d& cov) {
  if (samples.size() < 5) throw std::invalid_argument("selector fit: needs at least 5 samples");
  mean.setZero();
  for (const auto& s : samples) mean += s;
  mean /= static_cast<double>(samples.size());
  cov.setZero();
  for (const auto& s : samples) cov += (s - mean) * (s - mean).transpose();
  cov /= static_cast<double>(samples.size());
  cov += 1e-6 * Eigen::Matrix4d::Identity();
}

double AlgorithmSelector::p_f(const Scenario& sc, const ParkingSlot& slot) const {
  const Eigen::Matrix4d L = model_.box_cov.llt().matrixL();
  const Workspace& ws = sc.workspace;
  const int n = 256;
  int inside = 0;
  const int bases[4] = {2, 3, 5, 7};
  for (int i = 1; i <= n; ++i) {
    Eigen::Vector4d z;
    for (int k = 0; k < 4; ++k) z[k] = inv_norm(halton(i, bases[k]));
    const Eigen::Vector4d b = model_.box_mean + L * z;
    bool ok = true;
    for (double x : {b[0], b[2]})
      for (double y : {b[1], b[3]}) {
        const Point2 p = to_world(slot, x, y);
        if (p.x < ws.x_min || p.x > ws.x_max || p.y < ws.y_min || p.y > ws.y_max) ok = false;
      }
    inside += ok;
  }
  return static_cast<double>(inside) / n;
}

double AlgorithmSelector::rho_obs(const Scenario& sc, const ParkingSlot& slot) const {
  const auto& b = model_.box_mean;
  const double step = 0.5;
  std::vector<std::vector<Point2>> polys;
  for (const auto& o : sc.obstacles) polys.push_back(shape_polygon(o.shape));
  int total = 0, occ = 0;
  for (double x = b[0]; x <= b[2]; x += step)
    for (double y = b[1]; y <= b[3]; y += step) {
      ++total;
      const Point2 p = to_world(slot, x, y);
      bool hit = false;
      if (sc.grid) {
        const auto& g = *sc.grid;
        const int col = static_cast<int>(std::floor((p.x - g.origin_x) / g.resolution));
        const int row = static_cast<int>(std::floor((p.y - g.origin_y) / g.resolution));
        if (col >= 0 && row >= 0 && col < g.width && row < g.height && g.occupied(col, row))
          hit = true;
      }
      for (const auto& poly : polys)
        if (!hit && point_in_polygon(p, poly)) hit = true;
      occ += hit;
    }
  return total > 0 ? model_.k_obs * occ / total : 0.0;  // (4.4)
}

SelectorDecision AlgorithmSelector::decide(const Scenario& sc, const TrailerAxleState& start,
                                           const ParkingSlot& slot) const {
  SelectorDecision d;
  const Eigen::Vector4d e = relative_start(start, slot) - model_.start_mean;
  const double m2 = e.dot(model_.start_cov.ldlt().solve(e));
  d.likelihood = std::exp(-0.5 * m2);
  d.p_f = p_f(sc, slot);
  d.mu_l = model_.tau_s * d.likelihood + model_.tau_f * d.p_f;
  d.rho_obs = rho_obs(sc, slot);
  d.choose_iam = d.mu_l >= model_.mu_threshold && d.rho_obs <= model_.rho_threshold;
  return d;
}

}  // namespace dockpilot
