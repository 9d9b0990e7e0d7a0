#pragma once

#include <span>

#include "dockpilot/model/TruckTrailerState.hpp"

/// Exact 2-D predicates on points, segments and simple polygons in the world frame [m], shared by
/// level 2 of the collision check (TwoLevelCollisionChecker) and the scene loader. Every set is
/// closed: touching counts as intersecting, so the tests err on the side of a collision.
namespace dockpilot::geometry {

/// z of (a - o) x (b - o): > 0 when o, a, b turn counter-clockwise.
double cross(const Point2& o, const Point2& a, const Point2& b);

/// SEGMENTS-INTERSECT of thesis Algorithm 2 [42]: true when the closed segments p1p2 and p3p4
/// share a point (proper crossing, or an endpoint on the other segment).
bool segments_intersect(const Point2& p1, const Point2& p2, const Point2& p3, const Point2& p4);

/// Squared distance from p to the closed segment ab [m^2].
double point_segment_distance_sq(const Point2& p, const Point2& a, const Point2& b);

/// Squared distance between the closed segments p1p2 and p3p4 [m^2], 0 when they intersect.
double segment_distance_sq(const Point2& p1, const Point2& p2, const Point2& p3, const Point2& p4);

/// Crossing-number test: true when p lies in the interior of the simple polygon. Points on the
/// boundary may go either way; callers that need the closed set also test the boundary distance.
bool point_in_polygon(const Point2& p, std::span<const Point2> poly);

/// Signed area, > 0 for counter-clockwise vertex order [m^2].
double signed_area(std::span<const Point2> poly);

/// True when the polygon has >= 3 vertices, no zero-length edge, non-zero area and no two edges
/// that meet anywhere except the shared vertex of neighbouring edges. O(n^2).
bool polygon_is_simple(std::span<const Point2> poly);

/// True for a simple polygon whose turns all have the same sign (collinear vertices allowed).
bool polygon_is_convex(std::span<const Point2> poly);

/// Exact test "distance(A, B) <= margin" for two convex polygons (either orientation), i.e. A
/// overlaps B grown by a disc of radius margin (Minkowski sum). Separating-axis test on the edge
/// normals of both first: an axis with a gap > margin proves the distance exceeds it; overlap on
/// all axes proves intersection; otherwise the polygons are disjoint and their distance is the
/// smallest vertex-to-edge distance, computed exactly.
bool convex_polygons_within(std::span<const Point2> a, std::span<const Point2> b, double margin);

/// The same for simple polygons of any shape (non-convex allowed): some pair of edges closer
/// than margin, or one polygon wholly inside the other (a vertex of either lies inside the
/// other), which edge tests alone would miss.
bool polygons_within(std::span<const Point2> a, std::span<const Point2> b, double margin);

}  // namespace dockpilot::geometry
