#include "dockpilot/path/ReferencePath.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dockpilot {

namespace {

double wrap(double a) {
  constexpr double pi = std::numbers::pi, two_pi = 2.0 * std::numbers::pi;
  if (a > -pi && a <= pi) return a;  // the common case, without fmod
  a = std::fmod(a + pi, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - pi;
}

// Interpolates between samples a and b at fraction t (headings along the shorter way round).
PathSample lerp(const PathSample& a, const PathSample& b, double t) {
  PathSample r;
  r.x = a.x + t * (b.x - a.x);
  r.y = a.y + t * (b.y - a.y);
  r.heading = wrap(a.heading + t * wrap(b.heading - a.heading));
  r.curvature = a.curvature + t * (b.curvature - a.curvature);
  r.s = a.s + t * (b.s - a.s);
  return r;
}

// A sample extrapolated `ds` (signed) along the tangent of `base`.
PathSample extend(const PathSample& base, double ds) {
  PathSample r = base;
  r.x += ds * std::cos(base.heading);
  r.y += ds * std::sin(base.heading);
  r.s += ds;
  return r;
}

}  // namespace

ReferencePath::ReferencePath(std::vector<PathSample> samples) : samples_(std::move(samples)) {
  if (samples_.size() < 2) {
    throw std::invalid_argument("ReferencePath: needs at least 2 samples, got " +
                                std::to_string(samples_.size()));
  }
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const PathSample& p = samples_[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading) ||
        !std::isfinite(p.curvature) || !std::isfinite(p.s)) {
      throw std::invalid_argument("ReferencePath: sample " + std::to_string(i) +
                                  " has a non-finite field");
    }
    if (i > 0 && !(p.s > samples_[i - 1].s)) {
      throw std::invalid_argument("ReferencePath: s must be strictly increasing (sample " +
                                  std::to_string(i) + ")");
    }
  }
  segments_.reserve(samples_.size() - 1);
  for (std::size_t i = 0; i + 1 < samples_.size(); ++i) {
    const double ex = samples_[i + 1].x - samples_[i].x, ey = samples_[i + 1].y - samples_[i].y;
    const double len2 = ex * ex + ey * ey;
    segments_.push_back({ex, ey, len2 > 0.0 ? 1.0 / len2 : 0.0});
  }
}

std::size_t ReferencePath::segment_at(double s) const {
  // Last sample index i with s_i <= s, clamped to a valid segment [0, n-2].
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), s,
                                   [](double v, const PathSample& p) { return v < p.s; });
  std::size_t i = it == samples_.begin() ? 0 : static_cast<std::size_t>(it - samples_.begin()) - 1;
  return std::min(i, samples_.size() - 2);
}

PathSample ReferencePath::at(double s) const {
  if (samples_.empty()) throw std::logic_error("ReferencePath::at on an empty path");
  if (s <= samples_.front().s) return samples_.front();
  if (s >= samples_.back().s) return samples_.back();
  const std::size_t i = segment_at(s);
  const PathSample& a = samples_[i];
  const PathSample& b = samples_[i + 1];
  return lerp(a, b, (s - a.s) / (b.s - a.s));
}

PathProjection ReferencePath::project(double x, double y, double hint_s, double window,
                                      double back_window) const {
  if (samples_.empty()) throw std::logic_error("ReferencePath::project on an empty path");
  const std::size_t first = segment_at(hint_s - std::max(back_window, 0.0));
  const std::size_t last = segment_at(hint_s + std::max(window, 0.0));

  // Closest point over the window; t is kept unclamped at the two path ends so that a point
  // beyond an end projects onto the tangent extension.
  double best_d2 = std::numeric_limits<double>::infinity();
  std::size_t best_i = first;
  double best_t = 0.0;
  const std::size_t n_seg = samples_.size() - 1;
  for (std::size_t i = first; i <= last; ++i) {
    const PathSample& a = samples_[i];
    const Segment& sg = segments_[i];
    const double ex = sg.ex, ey = sg.ey;
    double t = ((x - a.x) * ex + (y - a.y) * ey) * sg.inv_len2;
    const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = i + 1 == n_seg ? std::numeric_limits<double>::infinity() : 1.0;
    t = std::clamp(t, lo, hi);
    const double px = a.x + t * ex - x, py = a.y + t * ey - y;
    const double d2 = px * px + py * py;
    if (d2 < best_d2 - 1e-12) {
      best_d2 = d2;
      best_i = i;
      best_t = t;
    }
  }

  PathProjection r;
  r.segment = best_i;
  const PathSample& a = samples_[best_i];
  const PathSample& b = samples_[best_i + 1];
  if (best_t < 0.0) {
    r.foot = extend(a, best_t * (b.s - a.s));
  } else if (best_t > 1.0) {
    r.foot = extend(b, (best_t - 1.0) * (b.s - a.s));
  } else {
    r.foot = lerp(a, b, best_t);
  }
  r.s = r.foot.s;
  // Sign from the local tangent at the foot point: > 0 on the left.
  const double c = std::cos(r.foot.heading), sn = std::sin(r.foot.heading);
  r.lateral_error = c * (y - r.foot.y) - sn * (x - r.foot.x);
  return r;
}

PathProjection ReferencePath::project_global(double x, double y) const {
  if (samples_.empty()) throw std::logic_error("ReferencePath::project_global on an empty path");
  // A window spanning the whole path; ties go to the smallest s (earliest part of the path).
  return project(x, y, samples_.front().s, length() - samples_.front().s + 1.0, 0.0);
}

PathSample ReferencePath::lookahead_point(double x, double y, double from_s,
                                          double lookahead) const {
  if (samples_.empty()) throw std::logic_error("ReferencePath::lookahead_point on an empty path");
  const PathSample start = at(from_s);
  const double d0 = std::sqrt((start.x - x) * (start.x - x) + (start.y - y) * (start.y - y));
  if (d0 >= lookahead) return start;  // already outside the circle: aim at the foot point
  const double L2 = lookahead * lookahead;
  // Triangle inequality: |p - q(s)| <= d0 + (s - from_s), so no point before
  // from_s + lookahead - d0 can be `lookahead` away. Start the walk there.
  const double skip_to = std::max(from_s, from_s + lookahead - d0 - 1e-9);
  std::size_t i = segment_at(skip_to);
  if (samples_[i].s < from_s) i = segment_at(from_s);
  const std::size_t n = samples_.size();
  for (; i + 1 < n; ++i) {
    const PathSample& b = samples_[i + 1];
    const double bx = b.x - x, by = b.y - y;
    if (bx * bx + by * by < L2) continue;
    // The circle is left on segment [i, i+1] (its start may lie before from_s on the first one,
    // in which case the crossing is searched from the start sample).
    const PathSample a = samples_[i].s < from_s ? start : samples_[i];
    const double ax = a.x - x, ay = a.y - y;
    const double ex = b.x - a.x, ey = b.y - a.y;
    // |a + t e|^2 = L^2, the larger root in [0, 1] (a is inside, b outside or on the circle).
    const double qa = ex * ex + ey * ey;
    const double qb = 2.0 * (ax * ex + ay * ey);
    const double qc = ax * ax + ay * ay - L2;
    double t = 1.0;
    if (qa > 0.0) {
      const double disc = std::max(qb * qb - 4.0 * qa * qc, 0.0);
      t = std::clamp((-qb + std::sqrt(disc)) / (2.0 * qa), 0.0, 1.0);
    }
    return lerp(a, b, t);
  }
  // The whole remaining path lies inside the circle: extend along the last tangent.
  const PathSample& e = samples_.back();
  const double ex = e.x - x, ey = e.y - y;
  const double c = std::cos(e.heading), sn = std::sin(e.heading);
  const double along = ex * c + ey * sn;
  const double rest2 = std::max(L2 - (ex * ex + ey * ey) + along * along, 0.0);
  return extend(e, -along + std::sqrt(rest2));
}

ReferencePath ReferencePath::with_extension(double length, double ds) const {
  if (samples_.empty()) throw std::logic_error("ReferencePath::with_extension on an empty path");
  if (!(length > 0.0) || !(ds > 0.0)) {
    throw std::invalid_argument("ReferencePath::with_extension: length and ds must be > 0");
  }
  std::vector<PathSample> v = samples_;
  const PathSample e = samples_.back();
  const auto n = static_cast<std::size_t>(std::ceil(length / ds - 1e-9));
  for (std::size_t i = 1; i <= n; ++i) {
    const double l = std::min(length, static_cast<double>(i) * ds);
    PathSample q = e;
    const double k = e.curvature;
    const double h = e.heading + k * l;
    if (std::abs(k * l) < 1e-12) {
      q.x = e.x + l * std::cos(e.heading);
      q.y = e.y + l * std::sin(e.heading);
    } else {
      q.x = e.x + (std::sin(h) - std::sin(e.heading)) / k;
      q.y = e.y - (std::cos(h) - std::cos(e.heading)) / k;
    }
    q.heading = wrap(h);
    q.s = e.s + l;
    v.push_back(q);
  }
  return ReferencePath(std::move(v));
}

namespace paths {

ReferencePath straight(double x0, double y0, double heading, double length, double ds) {
  if (!(length > 0.0) || !(ds > 0.0)) {
    throw std::invalid_argument("paths::straight: length and ds must be > 0");
  }
  const auto n = static_cast<std::size_t>(std::ceil(length / ds - 1e-9));
  std::vector<PathSample> v;
  v.reserve(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const double s = std::min(length, static_cast<double>(i) * ds);
    v.push_back({x0 + s * std::cos(heading), y0 + s * std::sin(heading), wrap(heading), 0.0, s});
  }
  return ReferencePath(std::move(v));
}

namespace {
void append_arc(std::vector<PathSample>& v, double& x, double& y, double& heading, double& s,
                double radius, double length, double ds) {
  const double k = 1.0 / radius;
  const auto n = static_cast<std::size_t>(std::ceil(length / ds - 1e-9));
  const double x0 = x, y0 = y, h0 = heading, s0 = s;
  for (std::size_t i = v.empty() ? 0 : 1; i <= n; ++i) {
    const double l = std::min(length, static_cast<double>(i) * ds);
    const double h = h0 + k * l;
    // Exact arc: centre at start + r * (-sin h0, cos h0).
    const double px = x0 + radius * (std::sin(h) - std::sin(h0));
    const double py = y0 - radius * (std::cos(h) - std::cos(h0));
    v.push_back({px, py, wrap(h), k, s0 + l});
  }
  x = v.back().x;
  y = v.back().y;
  heading = h0 + k * length;
  s = v.back().s;
}
void append_line(std::vector<PathSample>& v, double& x, double& y, double heading, double& s,
                 double length, double ds) {
  const auto n = static_cast<std::size_t>(std::ceil(length / ds - 1e-9));
  const double x0 = x, y0 = y, s0 = s;
  for (std::size_t i = v.empty() ? 0 : 1; i <= n; ++i) {
    const double l = std::min(length, static_cast<double>(i) * ds);
    v.push_back(
        {x0 + l * std::cos(heading), y0 + l * std::sin(heading), wrap(heading), 0.0, s0 + l});
  }
  x = v.back().x;
  y = v.back().y;
  s = v.back().s;
}
}  // namespace

ReferencePath arc(double x0, double y0, double heading, double radius, double length, double ds) {
  if (!(length > 0.0) || !(ds > 0.0) || !std::isfinite(radius) || radius == 0.0) {
    throw std::invalid_argument("paths::arc: length, ds must be > 0 and radius finite, != 0");
  }
  std::vector<PathSample> v;
  double x = x0, y = y0, h = heading, s = 0.0;
  append_arc(v, x, y, h, s, radius, length, ds);
  return ReferencePath(std::move(v));
}

ReferencePath figure_eight(double radius, double ds, double laps) {
  if (!(radius > 0.0) || !(ds > 0.0) || !(laps > 0.0)) {
    throw std::invalid_argument("paths::figure_eight: radius, ds and laps must be > 0");
  }
  // Start at the touching point heading +x, a CCW lap round the upper circle, then a CW lap
  // round the lower one. Curvature switches sign at the touching point (every 2 pi r).
  std::vector<PathSample> v;
  double x = 0.0, y = 0.0, h = 0.0, s = 0.0;
  const double circle = 2.0 * std::numbers::pi * radius;
  double left = laps * 2.0 * circle;
  for (int k = 0; left > 1e-9; ++k) {
    const double piece = std::min(circle, left);
    const std::size_t joint = v.empty() ? 0 : v.size() - 1;
    append_arc(v, x, y, h, s, k % 2 == 0 ? radius : -radius, piece, ds);
    // The shared sample at a switch carries the mean curvature (0): it belongs to both circles.
    if (k > 0) v[joint].curvature = 0.0;
    left -= piece;
  }
  return ReferencePath(std::move(v));
}

ReferencePath s_shape(double lead_in, double radius, double arc_length, double lead_out,
                      double ds) {
  if (!(lead_in >= 0.0) || !(radius > 0.0) || !(arc_length > 0.0) || !(lead_out >= 0.0) ||
      !(ds > 0.0)) {
    throw std::invalid_argument("paths::s_shape: lengths must be >= 0, radius and ds > 0");
  }
  std::vector<PathSample> v;
  double x = 0.0, y = 0.0, h = 0.0, s = 0.0;
  if (lead_in > 0.0) append_line(v, x, y, h, s, lead_in, ds);
  append_arc(v, x, y, h, s, radius, arc_length, ds);
  append_arc(v, x, y, h, s, -radius, arc_length, ds);
  if (lead_out > 0.0) append_line(v, x, y, h, s, lead_out, ds);
  return ReferencePath(std::move(v));
}

}  // namespace paths

}  // namespace dockpilot
