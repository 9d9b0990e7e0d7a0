#include "dockpilot/trajectory/SpeedProfile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dockpilot {

namespace {

// Transition duration for a speed change dv under the longitudinal limits (4.26)-(4.28).
double transition_duration(double dv, double max_curvature, const SpeedLimits& lim) {
  if (dv <= 0.0) return 0.0;
  double a = lim.a_max;
  if (max_curvature > 1e-9) {
    // (4.24) with R_min = 1 / max|K| and V_f = dv (the cruise speed reached).
    const double a1 = lim.jerk_lat_max / max_curvature / (3.0 * dv);
    a = std::min(a, a1);  // (4.25) as a bound: the smaller one
  }
  const double t_jerk = std::sqrt(6.0 * dv / lim.jerk_max);  // (4.26)
  const double t_acc = 1.5 * dv / a;                         // (4.27)/(4.28)
  return std::max(t_jerk, t_acc);
}

}  // namespace

SpeedProfile SpeedProfile::make(double length, double v_cap, double max_curvature,
                                const SpeedLimits& limits) {
  SpeedProfile p;
  p.length_ = std::max(0.0, length);
  if (p.length_ <= 0.0 || v_cap <= 0.0) return p;
  // Distance of one transition is v T / 2, so both take v T(v); T(v) grows with v, so bisect on
  // the largest v with v T(v) <= L.
  auto need = [&](double v) { return v * transition_duration(v, max_curvature, limits); };
  double v = v_cap;
  if (need(v) > p.length_) {
    double lo = 0.0, hi = v_cap;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (need(mid) <= p.length_ ? lo : hi) = mid;
    }
    v = lo;
  }
  p.v_c_ = v;
  p.T_ = transition_duration(v, max_curvature, limits);
  const double cruise_len = std::max(0.0, p.length_ - v * p.T_);
  p.cruise_time_ = v > 0.0 ? cruise_len / v : 0.0;
  p.total_ = 2.0 * p.T_ + p.cruise_time_;
  return p;
}

// (4.22)/(4.23) with v_i = 0, v_f = v_c on the acceleration, mirrored on the deceleration.
double SpeedProfile::distance_at(double t) const {
  if (total_ <= 0.0) return 0.0;
  t = std::clamp(t, 0.0, total_);
  const double T = T_, v = v_c_;
  auto acc_s = [&](double tt) {
    if (T <= 0.0) return 0.0;
    const double u = tt / T;
    return v * T * (u * u * u - 0.5 * u * u * u * u);
  };
  if (t <= T) return acc_s(t);
  const double s1 = v * T * 0.5;
  if (t <= T + cruise_time_) return s1 + v * (t - T);
  const double td = total_ - t;  // time left
  return length_ - acc_s(td);
}

double SpeedProfile::speed_at(double t) const {
  if (total_ <= 0.0 || t <= 0.0 || t >= total_) return 0.0;
  const double T = T_;
  auto acc_v = [&](double tt) {
    const double u = tt / T;
    return v_c_ * (3.0 * u * u - 2.0 * u * u * u);
  };
  if (t <= T) return acc_v(t);
  if (t <= T + cruise_time_) return v_c_;
  return acc_v(total_ - t);
}

double SpeedProfile::accel_at(double t) const {
  if (total_ <= 0.0 || t <= 0.0 || t >= total_) return 0.0;
  const double T = T_;
  auto acc_a = [&](double tt) {
    const double u = tt / T;
    return v_c_ / T * (6.0 * u - 6.0 * u * u);
  };
  if (t <= T) return acc_a(t);
  if (t <= T + cruise_time_) return 0.0;
  return -acc_a(total_ - t);
}

double SpeedProfile::jerk_at(double t) const {
  if (total_ <= 0.0 || t < 0.0 || t > total_) return 0.0;
  const double T = T_;
  auto acc_j = [&](double tt) {
    const double u = tt / T;
    return v_c_ / (T * T) * (6.0 - 12.0 * u);
  };
  if (t <= T) return acc_j(t);
  if (t <= T + cruise_time_) return 0.0;
  return acc_j(total_ - t);
}

double SpeedProfile::time_at(double s) const {
  if (total_ <= 0.0) return 0.0;
  if (s <= 0.0) return 0.0;
  if (s >= length_) return total_;
  double lo = 0.0, hi = total_;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (distance_at(mid) < s ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {
double speed_cap(const Maneuver& m, const VehicleParams& vehicle, const SpeedLimits& limits,
                 bool steering_rate) {
  double cap = std::numeric_limits<double>::infinity();
  const auto& s = m.samples;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double k = std::abs(s[i].curvature);
    if (k > 1e-9) cap = std::min(cap, std::sqrt(limits.a_lat_max / k));
    if (i + 1 < s.size()) {
      const double ds = s[i + 1].s - s[i].s;
      if (ds <= 1e-9) continue;
      const double dk = std::abs(s[i + 1].curvature - s[i].curvature) / ds;
      const double da = std::abs(s[i + 1].steering - s[i].steering) / ds;
      if (dk > 1e-12) cap = std::min(cap, std::cbrt(limits.jerk_lat_max / dk));
      if (steering_rate && da > 1e-12)
        cap = std::min(cap, limits.steering_rate_fraction * vehicle.alpha_rate_max / da);
    }
  }
  return cap;
}

void profile(Plan& plan, const SpeedLimits& limits, const std::vector<double>* cruise_caps) {
  double t0 = 0.0;
  double prev_steering = std::numeric_limits<double>::quiet_NaN();
  for (auto& m : plan.maneuvers) {
    if (m.samples.empty()) continue;
    // Standstill re-steer to this maneuver's initial steering angle (6.3.1).
    if (!std::isnan(prev_steering))
      t0 += std::abs(m.samples.front().steering - prev_steering) / plan.vehicle.alpha_rate_max;
    const bool fwd = m.direction == Direction::Forward;
    double kmax = 0.0;
    for (const auto& p : m.samples) kmax = std::max(kmax, std::abs(p.curvature));
    const std::size_t k = static_cast<std::size_t>(&m - plan.maneuvers.data());
    const double geometric =
        cruise_caps ? std::min((*cruise_caps)[k], speed_cap(m, plan.vehicle, limits, false))
                    : speed_cap(m, plan.vehicle, limits, true);
    const double cap =
        std::max(limits.v_min, std::min(fwd ? limits.v_forward : limits.v_reverse, geometric));
    const SpeedProfile prof = SpeedProfile::make(m.length(), cap, kmax, limits);
    const double sign = fwd ? 1.0 : -1.0;
    for (auto& p : m.samples) {
      const double t = prof.time_at(p.s);
      p.t = t0 + t;
      p.v = sign * prof.speed_at(t);
    }
    m.samples.front().v = 0.0;
    m.samples.back().v = 0.0;
    t0 += prof.duration();
    prev_steering = m.samples.back().steering;
  }
}

}  // namespace

double geometric_speed_cap(const Maneuver& m, const VehicleParams& vehicle,
                           const SpeedLimits& limits) {
  return speed_cap(m, vehicle, limits, true);
}

void apply_speed_profile(Plan& plan, const SpeedLimits& limits) { profile(plan, limits, nullptr); }

void apply_speed_profile(Plan& plan, const SpeedLimits& limits,
                         const std::vector<double>& cruise_caps) {
  if (cruise_caps.size() != plan.maneuvers.size())
    throw std::invalid_argument("apply_speed_profile: one cruise cap per maneuver");
  profile(plan, limits, &cruise_caps);
}

}  // namespace dockpilot
