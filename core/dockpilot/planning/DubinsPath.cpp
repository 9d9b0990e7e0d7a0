#include "dockpilot/planning/DubinsPath.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace dockpilot {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double mod2pi(double a) {
  double r = std::fmod(a, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r;
}

// Normalised words (unit radius): start at the origin heading 0 after rotation; d is the
// normalised distance, a/b the start/end headings relative to the line joining the poses.
struct Word {
  double t = -1.0, p = -1.0, q = -1.0;  // piece lengths in radians / normalised units
  int s1 = 0, s2 = 0, s3 = 0;           // +1 left, -1 right, 0 straight
};

}  // namespace

std::optional<DubinsPath> DubinsPath::shortest(const Pose2& from, const Pose2& to, double radius) {
  if (!(radius > 0.0)) return std::nullopt;
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / radius;
  const double th = std::atan2(dy, dx);
  const double a = mod2pi(from.yaw - th);
  const double b = mod2pi(to.yaw - th);
  const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b);
  const double cab = std::cos(a - b);

  Word words[6];
  {  // LSL
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(cb - ca, d + sa - sb);
      words[0] = {mod2pi(-a + tmp), std::sqrt(p2), mod2pi(b - tmp), 1, 0, 1};
    }
  }
  {  // RSR
    const double p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa);
    if (p2 >= 0.0) {
      const double tmp = std::atan2(ca - cb, d - sa + sb);
      words[1] = {mod2pi(a - tmp), std::sqrt(p2), mod2pi(-b + tmp), -1, 0, -1};
    }
  }
  {  // LSR
    const double p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      words[2] = {mod2pi(-a + tmp), p, mod2pi(-mod2pi(b) + tmp), 1, 0, -1};
    }
  }
  {  // RSL
    const double p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb);
    if (p2 >= 0.0) {
      const double p = std::sqrt(p2);
      const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      words[3] = {mod2pi(a - tmp), p, mod2pi(b - tmp), -1, 0, 1};
    }
  }
  {  // RLR
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
    if (std::abs(tmp) <= 1.0) {
      const double p = mod2pi(kTwoPi - std::acos(tmp));
      const double t = mod2pi(a - std::atan2(ca - cb, d - sa + sb) + p / 2.0);
      words[4] = {t, p, mod2pi(a - b - t + p), -1, 1, -1};
    }
  }
  {  // LRL
    const double tmp = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
    if (std::abs(tmp) <= 1.0) {
      const double p = mod2pi(kTwoPi - std::acos(tmp));
      const double t = mod2pi(-a - std::atan2(ca - cb, d + sa - sb) + p / 2.0);
      words[5] = {t, p, mod2pi(mod2pi(b) - a - t + p), 1, -1, 1};
    }
  }

  double best = std::numeric_limits<double>::infinity();
  const Word* chosen = nullptr;
  for (const Word& w : words) {
    if (w.t < 0.0) continue;
    const double len = w.t + w.p + w.q;
    if (len < best) {
      best = len;
      chosen = &w;
    }
  }
  if (chosen == nullptr) return std::nullopt;
  DubinsPath out;
  const double k = 1.0 / radius;
  out.pieces[0] = {chosen->s1 * k, chosen->t * radius};
  out.pieces[1] = {chosen->s2 * k, chosen->p * radius};
  out.pieces[2] = {chosen->s3 * k, chosen->q * radius};
  return out;
}

}  // namespace dockpilot
