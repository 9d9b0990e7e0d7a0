#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dockpilot::svg {

/// A point in whatever frame the caller works in: screen pixels (x right, y down) for
/// SvgDocument, world metres (x east, y north) for ViewTransform::to_screen.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// Axis-aligned rectangle in screen pixels (x right, y down).
struct ScreenRect {
  double x = 0.0;
  double y = 0.0;
  double width = 0.0;
  double height = 0.0;
};

/// Axis-aligned world bounds [m] (or any data units), min < max on both axes.
struct Bounds {
  double x_min = 0.0, y_min = 0.0, x_max = 1.0, y_max = 1.0;

  /// Smallest bounds holding all points (degenerate extents are widened by 1 unit so the
  /// transform stays finite). Non-finite points are skipped.
  static Bounds of(const std::vector<Vec2>& points);
  /// Grows to include p (non-finite p is ignored).
  void include(Vec2 p);
  /// Grows every side by margin.
  Bounds padded(double margin) const;
};

/// World-to-screen map with y up: world (x_min, y_max) lands at the top-left of the screen
/// rectangle, world y grows upwards. With equal_aspect the same scale is used on both axes
/// and the drawing is centred (a metre is a metre in both directions, for path plots).
class ViewTransform {
 public:
  ViewTransform() = default;
  ViewTransform(const Bounds& world, const ScreenRect& screen, bool equal_aspect);

  Vec2 to_screen(Vec2 world) const;
  Vec2 to_world(Vec2 screen) const;
  double scale_x() const { return sx_; }  ///< [px per unit]
  double scale_y() const { return sy_; }  ///< [px per unit], > 0 (the flip is in to_screen)
  /// The world bounds actually visible (wider than requested on one axis with equal_aspect).
  const Bounds& visible() const { return visible_; }
  const ScreenRect& screen() const { return screen_; }

 private:
  Bounds visible_;
  ScreenRect screen_;
  double sx_ = 1.0, sy_ = 1.0;
};

/// Presentation attributes. Empty strings are left out of the output.
struct Style {
  std::string stroke = "none";
  double stroke_width = 1.0;
  std::string fill = "none";
  double opacity = 1.0;  ///< whole-element opacity, 1 = omitted
  std::string dash;      ///< stroke-dasharray, e.g. "4 3"
  std::string extra;     ///< further raw attributes, already escaped by the caller

  static Style line(const std::string& colour, double width = 1.0, const std::string& dash = "");
  static Style filled(const std::string& fill, const std::string& stroke = "none",
                      double width = 1.0, double opacity = 1.0);
};

enum class Anchor { Start, Middle, End };

struct TextStyle {
  double size = 12.0;  ///< [px]
  std::string fill = "#222";
  Anchor anchor = Anchor::Start;
  bool bold = false;
  double rotate = 0.0;  ///< [deg] clockwise on screen, about the anchor point
  std::string family = "sans-serif";
};

/// Escapes &, <, >, " and ' for use in text content and attribute values. Characters that are
/// not allowed in XML 1.0 (control characters other than tab/newline/CR) are dropped.
std::string escape_xml(const std::string& s);

/// Formats a coordinate compactly: fixed with `decimals`, trailing zeros removed, "-0" -> "0".
/// Non-finite values format as "0" so the document always stays valid.
std::string format_number(double v, int decimals = 2);

/// Formats a figure for a caption: exactly `decimals` decimals, as printf's "%.*f".
std::string format_fixed(double v, int decimals);

/// Degrees per radian, for captions and plot axes in [deg].
inline constexpr double kRadToDeg = 57.29577951308232;

/// Builds one standalone SVG document in screen pixels (x right, y down). Elements are appended
/// in paint order; groups nest with begin_group/end_group. Non-finite coordinates are never
/// written (a polyline breaks at them).
class SvgDocument {
 public:
  SvgDocument(double width, double height);

  double width() const { return width_; }
  double height() const { return height_; }

  void background(const std::string& fill);
  void line(Vec2 a, Vec2 b, const Style& style);
  /// Open polyline. Non-finite points split it into several polylines.
  void polyline(const std::vector<Vec2>& points, const Style& style);
  void polygon(const std::vector<Vec2>& points, const Style& style);
  void circle(Vec2 centre, double radius, const Style& style);
  void rect(const ScreenRect& r, const Style& style);
  void text(Vec2 at, const std::string& content, const TextStyle& style = {});
  /// <title> child of the current group (tooltips in browsers).
  void title(const std::string& content);

  /// World-frame variants: map every point through `view` first (y up).
  void polyline(const ViewTransform& view, const std::vector<Vec2>& world, const Style& style);
  void polygon(const ViewTransform& view, const std::vector<Vec2>& world, const Style& style);
  void circle(const ViewTransform& view, Vec2 world_centre, double radius_px, const Style& style);

  /// Opens <g>; id and clip_id (a clipPath id from add_clip_rect) may be empty.
  void begin_group(const std::string& id = "", const Style* style = nullptr,
                   const std::string& clip_id = "");
  void end_group();
  /// Defines a rectangular clipPath in <defs> and returns its id.
  std::string add_clip_rect(const ScreenRect& r);

  /// The complete document. Throws std::logic_error if groups are left open.
  std::string str() const;

 private:
  std::string attrs(const Style& s) const;
  void emit(const std::string& element);

  double width_, height_;
  std::string defs_;
  std::string body_;
  int depth_ = 0;
  int next_clip_ = 0;
};

/// "Nice" tick positions (1, 2, 5 x 10^k steps) covering [lo, hi] with about `target` ticks.
/// Returns the ticks inside [lo, hi] (inclusive, with a relative tolerance of 1e-9).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// One named data series of a plot panel.
struct Series {
  std::string name;
  std::string colour = "#1f77b4";
  std::vector<Vec2> points;  ///< data units; non-finite points break the line
  double width = 1.5;
  std::string dash;
  bool markers = false;  ///< draw a small circle at every point instead of only a line
};

/// A horizontal reference line (e.g. a steering limit), dashed, labelled at the right.
struct HLine {
  double y = 0.0;
  std::string label;
  std::string colour = "#999";
};

/// A vertical band over an x interval (e.g. the time a maneuver drove forward), drawn behind
/// the data over the whole height of the plotting area.
struct XBand {
  double x0 = 0.0;
  double x1 = 0.0;
  std::string fill = "#d9d9d9";
  double opacity = 0.5;  ///< the grid, drawn before, stays visible through it
};

/// A framed x-y plot: axes with nice ticks and labels, grid, several series, legend.
/// `value against time` panels use equal_aspect = false; path plots use equal_aspect = true.
struct PlotPanel {
  ScreenRect area;  ///< the whole panel including labels
  std::string title;
  std::string x_label;
  std::string y_label;
  bool equal_aspect = false;
  std::optional<Bounds> bounds;  ///< data range; default: fitted to the series (+5 % padding)
  std::vector<Series> series;
  std::vector<HLine> hlines;
  std::vector<XBand> bands;
  bool legend = true;
  /// Drawn first inside the clipped plotting area, in data units through the transform (e.g.
  /// the scene under a path plot).
  std::function<void(SvgDocument&, const ViewTransform&)> underlay;

  /// Draws the panel and returns the transform of its plotting area, so the caller can add
  /// more elements (footprints, markers) in data units. The series are clipped to the area.
  ViewTransform draw(SvgDocument& doc) const;
};

}  // namespace dockpilot::svg
