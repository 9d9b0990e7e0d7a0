#pragma once

#include <cstddef>
#include <vector>

namespace dockpilot {

/// Driving direction of one maneuver.
enum class Direction { Forward, Reverse };

/// One sample of the reference a controller's guidance point follows: the truck rear axle in
/// forward maneuvers, the trailer axle in reverse ones (5.1). World frame ENU.
struct PathSample {
  double x = 0.0;          ///< [m]
  double y = 0.0;          ///< [m]
  double heading = 0.0;    ///< [rad] tangent direction of increasing s (CCW from +x). In reverse
                           ///< maneuvers this is the direction of travel, i.e. the body heading
                           ///< plus pi.
  double curvature = 0.0;  ///< [1/m] signed, > 0 turning left along increasing s
  double s = 0.0;          ///< [m] arc length from the maneuver start, strictly increasing
};

/// Projection of a point onto a ReferencePath.
struct PathProjection {
  std::size_t segment = 0;     ///< index i of the segment [i, i+1] holding the foot point
  double s = 0.0;              ///< [m] arc length of the foot point
  double lateral_error = 0.0;  ///< [m] signed distance, > 0 when the point is LEFT of the path
                               ///< (seen along increasing s)
  PathSample foot;             ///< interpolated sample at the foot point
};

/// A densely sampled reference of one maneuver (a polyline with headings and curvatures).
/// Projection and look-ahead searches are local: they start from a hint (the previous
/// projection) and only move forward within a bounded window, so a path that passes close to
/// itself (figure-eight crossing) never makes the guidance point jump to a later part.
class ReferencePath {
 public:
  ReferencePath() = default;
  /// Throws std::invalid_argument for fewer than 2 samples or non-increasing s.
  explicit ReferencePath(std::vector<PathSample> samples);

  const std::vector<PathSample>& samples() const { return samples_; }
  /// Index i of the segment [i, i+1] holding arc length s (clamped to the path).
  std::size_t segment_index(double s) const { return segment_at(s); }
  double length() const { return samples_.empty() ? 0.0 : samples_.back().s; }
  bool empty() const { return samples_.empty(); }

  /// Interpolated sample at arc length s (clamped to [0, length]).
  PathSample at(double s) const;

  /// Closest point to (x, y) among segments whose arc length lies in
  /// [hint_s - back_window, hint_s + window]. Beyond the path end the foot point is extrapolated
  /// along the last tangent so the lateral error stays meaningful.
  PathProjection project(double x, double y, double hint_s, double window,
                         double back_window = 1.0) const;

  /// A copy extended at its end by `length` [m] along the circle (or line) of the final sample's
  /// curvature, sampled every ds: the reference beyond the end of a measured run (closed
  /// circuits, look-ahead past a lap end) without a curvature change at the end.
  ReferencePath with_extension(double length, double ds = 0.05) const;

  /// Global projection (whole path). Use only without a previous projection (first call).
  PathProjection project_global(double x, double y) const;

  /// First point at Euclidean distance `lookahead` from (x, y), searched forward along the path
  /// from arc length `from_s`; the path end (extended along its last tangent) when no point of
  /// the remaining path is that far.
  PathSample lookahead_point(double x, double y, double from_s, double lookahead) const;

 private:
  std::size_t segment_at(double s) const;
  struct Segment {
    double ex, ey, inv_len2;  // chord to the next sample and 1 / |chord|^2 (0 if degenerate)
  };
  std::vector<PathSample> samples_;
  std::vector<Segment> segments_;
};

/// Builders for reference paths used by benchmarks and tests.
namespace paths {
/// Straight line from (x0, y0) along heading, sampled every ds.
ReferencePath straight(double x0, double y0, double heading, double length, double ds = 0.05);
/// Circle arc of signed radius (> 0 CCW), starting at (x0, y0) with tangent heading.
ReferencePath arc(double x0, double y0, double heading, double radius, double length,
                  double ds = 0.05);
/// Figure eight: two circles of radius r touching at the origin, one full lap.
/// Starts at the origin heading +x, a CCW lap round the upper circle (centre (0, r)), then a CW
/// lap round the lower one (centre (0, -r)); length 4 pi r. The curvature switches from +1/r to
/// -1/r at s = 2 pi r, where the path passes through its own start point again. `laps` > 1
/// repeats it (a fraction allowed), e.g. to give a closed-loop run look-ahead past one lap.
ReferencePath figure_eight(double radius, double ds = 0.05, double laps = 1.0);
/// S shape: `lead_in` of straight line from the origin along +x, a left arc of `radius` and
/// `arc_length`, the same arc to the right, then `lead_out` of straight line.
ReferencePath s_shape(double lead_in, double radius, double arc_length, double lead_out,
                      double ds = 0.05);
}  // namespace paths

}  // namespace dockpilot
