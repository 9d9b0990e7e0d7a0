#include "io/SvgWriter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace dockpilot::svg {

namespace {

bool finite(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

std::string points_attr(const std::vector<Vec2>& pts, std::size_t begin, std::size_t end) {
  std::string out;
  out.reserve((end - begin) * 14);
  for (std::size_t i = begin; i < end; ++i) {
    if (i > begin) out += ' ';
    out += format_number(pts[i].x);
    out += ',';
    out += format_number(pts[i].y);
  }
  return out;
}

const char* anchor_name(Anchor a) {
  switch (a) {
    case Anchor::Middle:
      return "middle";
    case Anchor::End:
      return "end";
    case Anchor::Start:
      break;
  }
  return "start";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Bounds / ViewTransform

Bounds Bounds::of(const std::vector<Vec2>& points) {
  Bounds b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : points) b.include(p);
  if (!(b.x_min <= b.x_max)) b.x_min = 0.0, b.x_max = 1.0;
  if (!(b.y_min <= b.y_max)) b.y_min = 0.0, b.y_max = 1.0;
  if (b.x_max - b.x_min <= 0.0) b.x_min -= 0.5, b.x_max += 0.5;
  if (b.y_max - b.y_min <= 0.0) b.y_min -= 0.5, b.y_max += 0.5;
  return b;
}

void Bounds::include(Vec2 p) {
  if (!finite(p)) return;
  x_min = std::min(x_min, p.x);
  x_max = std::max(x_max, p.x);
  y_min = std::min(y_min, p.y);
  y_max = std::max(y_max, p.y);
}

Bounds Bounds::padded(double m) const {
  return {x_min - m, y_min - m, x_max + m, y_max + m};
}

ViewTransform::ViewTransform(const Bounds& world, const ScreenRect& screen, bool equal_aspect)
    : visible_(world), screen_(screen) {
  if (!(world.x_max > world.x_min) || !(world.y_max > world.y_min) || !(screen.width > 0.0) ||
      !(screen.height > 0.0)) {
    throw std::invalid_argument("ViewTransform: empty world bounds or screen rectangle");
  }
  sx_ = screen.width / (world.x_max - world.x_min);
  sy_ = screen.height / (world.y_max - world.y_min);
  if (equal_aspect) {
    // Use the smaller scale on both axes and widen the other axis symmetrically.
    const double s = std::min(sx_, sy_);
    const double half_w = 0.5 * screen.width / s;
    const double half_h = 0.5 * screen.height / s;
    const double cx = 0.5 * (world.x_min + world.x_max);
    const double cy = 0.5 * (world.y_min + world.y_max);
    visible_ = {cx - half_w, cy - half_h, cx + half_w, cy + half_h};
    sx_ = sy_ = s;
  }
}

Vec2 ViewTransform::to_screen(Vec2 w) const {
  return {screen_.x + (w.x - visible_.x_min) * sx_,
          screen_.y + (visible_.y_max - w.y) * sy_};  // y up in the world, down on screen
}

Vec2 ViewTransform::to_world(Vec2 s) const {
  return {visible_.x_min + (s.x - screen_.x) / sx_, visible_.y_max - (s.y - screen_.y) / sy_};
}

// ---------------------------------------------------------------------------------------------
// Style / formatting

Style Style::line(const std::string& colour, double width, const std::string& dash) {
  Style s;
  s.stroke = colour;
  s.stroke_width = width;
  s.dash = dash;
  return s;
}

Style Style::filled(const std::string& fill, const std::string& stroke, double width,
                    double opacity) {
  Style s;
  s.fill = fill;
  s.stroke = stroke;
  s.stroke_width = width;
  s.opacity = opacity;
  return s;
}

std::string escape_xml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 forbids C0 controls except tab, LF, CR; drop them rather than emit an
        // unparseable document. Bytes >= 0x80 (UTF-8) pass through unchanged.
        if (c < 0x20 && ch != '\t' && ch != '\n' && ch != '\r') break;
        out += ch;
    }
  }
  return out;
}

std::string format_fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), v);
  return buf;
}

std::string format_number(double v, int decimals) {
  if (!std::isfinite(v)) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), v);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// ---------------------------------------------------------------------------------------------
// SvgDocument

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {
  if (!(width > 0.0) || !(height > 0.0) || !std::isfinite(width) || !std::isfinite(height)) {
    throw std::invalid_argument("SvgDocument: width and height must be positive and finite");
  }
}

std::string SvgDocument::attrs(const Style& s) const {
  std::string a;
  a += " fill=\"" + escape_xml(s.fill.empty() ? "none" : s.fill) + "\"";
  a += " stroke=\"" + escape_xml(s.stroke.empty() ? "none" : s.stroke) + "\"";
  if (s.stroke != "none" && !s.stroke.empty()) {
    a += " stroke-width=\"" + format_number(s.stroke_width, 3) + "\"";
    a += " stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  }
  if (!s.dash.empty()) a += " stroke-dasharray=\"" + escape_xml(s.dash) + "\"";
  if (s.opacity < 1.0) a += " opacity=\"" + format_number(std::max(0.0, s.opacity), 3) + "\"";
  if (!s.extra.empty()) a += " " + s.extra;
  return a;
}

void SvgDocument::emit(const std::string& element) {
  body_.append(static_cast<std::size_t>(2 * (depth_ + 1)), ' ');
  body_ += element;
  body_ += '\n';
}

void SvgDocument::background(const std::string& fill) {
  rect({0.0, 0.0, width_, height_}, Style::filled(fill));
}

void SvgDocument::line(Vec2 a, Vec2 b, const Style& style) {
  if (!finite(a) || !finite(b)) return;
  emit("<line x1=\"" + format_number(a.x) + "\" y1=\"" + format_number(a.y) + "\" x2=\"" +
       format_number(b.x) + "\" y2=\"" + format_number(b.y) + "\"" + attrs(style) + "/>");
}

void SvgDocument::polyline(const std::vector<Vec2>& points, const Style& style) {
  std::size_t i = 0;
  while (i < points.size()) {
    while (i < points.size() && !finite(points[i])) ++i;
    std::size_t j = i;
    while (j < points.size() && finite(points[j])) ++j;
    if (j - i >= 2) {
      emit("<polyline points=\"" + points_attr(points, i, j) + "\"" + attrs(style) + "/>");
    }
    i = j;
  }
}

void SvgDocument::polygon(const std::vector<Vec2>& points, const Style& style) {
  if (points.size() < 3) return;
  if (!std::all_of(points.begin(), points.end(), finite)) return;
  emit("<polygon points=\"" + points_attr(points, 0, points.size()) + "\"" + attrs(style) + "/>");
}

void SvgDocument::circle(Vec2 c, double r, const Style& style) {
  if (!finite(c) || !std::isfinite(r) || r < 0.0) return;
  emit("<circle cx=\"" + format_number(c.x) + "\" cy=\"" + format_number(c.y) + "\" r=\"" +
       format_number(r) + "\"" + attrs(style) + "/>");
}

void SvgDocument::rect(const ScreenRect& r, const Style& style) {
  if (!finite({r.x, r.y}) || !finite({r.width, r.height}) || r.width < 0.0 || r.height < 0.0) {
    return;
  }
  emit("<rect x=\"" + format_number(r.x) + "\" y=\"" + format_number(r.y) + "\" width=\"" +
       format_number(r.width) + "\" height=\"" + format_number(r.height) + "\"" + attrs(style) +
       "/>");
}

void SvgDocument::text(Vec2 at, const std::string& content, const TextStyle& ts) {
  if (!finite(at)) return;
  std::string e = "<text x=\"" + format_number(at.x) + "\" y=\"" + format_number(at.y) + "\"";
  e += " font-size=\"" + format_number(ts.size) + "\"";
  e += " font-family=\"" + escape_xml(ts.family) + "\"";
  e += " fill=\"" + escape_xml(ts.fill) + "\"";
  e += std::string(" text-anchor=\"") + anchor_name(ts.anchor) + "\"";
  if (ts.bold) e += " font-weight=\"bold\"";
  if (ts.rotate != 0.0) {
    e += " transform=\"rotate(" + format_number(ts.rotate) + " " + format_number(at.x) + " " +
         format_number(at.y) + ")\"";
  }
  e += ">" + escape_xml(content) + "</text>";
  emit(e);
}

void SvgDocument::title(const std::string& content) {
  emit("<title>" + escape_xml(content) + "</title>");
}

void SvgDocument::polyline(const ViewTransform& view, const std::vector<Vec2>& world,
                           const Style& style) {
  std::vector<Vec2> s;
  s.reserve(world.size());
  for (const auto& p : world) s.push_back(finite(p) ? view.to_screen(p) : p);
  polyline(s, style);
}

void SvgDocument::polygon(const ViewTransform& view, const std::vector<Vec2>& world,
                          const Style& style) {
  std::vector<Vec2> s;
  s.reserve(world.size());
  for (const auto& p : world) s.push_back(view.to_screen(p));
  polygon(s, style);
}

void SvgDocument::circle(const ViewTransform& view, Vec2 world_centre, double radius_px,
                         const Style& style) {
  circle(view.to_screen(world_centre), radius_px, style);
}

void SvgDocument::begin_group(const std::string& id, const Style* style,
                              const std::string& clip_id) {
  std::string e = "<g";
  if (!id.empty()) e += " id=\"" + escape_xml(id) + "\"";
  if (style != nullptr) e += attrs(*style);
  if (!clip_id.empty()) e += " clip-path=\"url(#" + escape_xml(clip_id) + ")\"";
  e += ">";
  emit(e);
  ++depth_;
}

void SvgDocument::end_group() {
  if (depth_ == 0) throw std::logic_error("SvgDocument::end_group without begin_group");
  --depth_;
  emit("</g>");
}

std::string SvgDocument::add_clip_rect(const ScreenRect& r) {
  const std::string id = "clip" + std::to_string(next_clip_++);
  defs_ += "    <clipPath id=\"" + id + "\"><rect x=\"" + format_number(r.x) + "\" y=\"" +
           format_number(r.y) + "\" width=\"" + format_number(r.width) + "\" height=\"" +
           format_number(r.height) + "\"/></clipPath>\n";
  return id;
}

std::string SvgDocument::str() const {
  if (depth_ != 0) throw std::logic_error("SvgDocument::str with unclosed groups");
  const std::string w = format_number(width_), h = format_number(height_);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + w + "\" height=\"" +
         h + "\" viewBox=\"0 0 " + w + " " + h + "\">\n";
  if (!defs_.empty()) out += "  <defs>\n" + defs_ + "  </defs>\n";
  out += body_;
  out += "</svg>\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// Plotting

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || target < 1) return ticks;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 0.0) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
  const double tol = 1e-9 * (hi - lo);
  for (double k = std::ceil((lo - tol) / step);; k += 1.0) {
    double t = k * step;
    if (t > hi + tol) break;
    if (std::abs(t) < 1e-12 * step) t = 0.0;
    ticks.push_back(t);
    if (ticks.size() > 1000) break;  // cannot happen with a finite range; keeps the loop bounded
  }
  return ticks;
}

namespace {

std::string tick_label(double v, double step) {
  // Enough decimals to tell neighbouring ticks apart.
  int decimals = 0;
  if (step > 0.0 && step < 1.0) decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return format_number(v, std::min(decimals, 6));
}

}  // namespace

ViewTransform PlotPanel::draw(SvgDocument& doc) const {
  // Layout: title on top, y label at the left, tick labels inside the margins.
  const double left = 62.0, right = 14.0, top = title.empty() ? 12.0 : 28.0, bottom = 44.0;
  const ScreenRect plot{area.x + left, area.y + top, std::max(10.0, area.width - left - right),
                        std::max(10.0, area.height - top - bottom)};

  Bounds b;
  if (bounds) {
    b = *bounds;
  } else {
    std::vector<Vec2> all;
    for (const auto& s : series) all.insert(all.end(), s.points.begin(), s.points.end());
    for (const auto& h : hlines) {
      if (!all.empty()) all.push_back({all.front().x, h.y});
    }
    b = Bounds::of(all);
    const double px = 0.05 * (b.x_max - b.x_min), py = 0.05 * (b.y_max - b.y_min);
    b = {b.x_min - (equal_aspect ? px : 0.0), b.y_min - py, b.x_max + (equal_aspect ? px : 0.0),
         b.y_max + py};
  }
  const ViewTransform view(b, plot, equal_aspect);
  const Bounds& vis = view.visible();

  doc.begin_group();
  doc.rect(plot, Style::filled("#ffffff", "#444", 1.0));

  // Grid and ticks.
  const TextStyle tick_text{10.0, "#333", Anchor::Middle};
  const auto xt = nice_ticks(vis.x_min, vis.x_max, equal_aspect ? 8 : 8);
  const auto yt = nice_ticks(vis.y_min, vis.y_max, 5);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double x : xt) {
    const Vec2 p = view.to_screen({x, vis.y_min});
    doc.line({p.x, plot.y}, {p.x, plot.y + plot.height}, Style::line("#e4e4e4", 0.8));
    doc.line({p.x, plot.y + plot.height}, {p.x, plot.y + plot.height + 4}, Style::line("#444"));
    doc.text({p.x, plot.y + plot.height + 15}, tick_label(x, xstep), tick_text);
  }
  TextStyle ytick = tick_text;
  ytick.anchor = Anchor::End;
  for (double y : yt) {
    const Vec2 p = view.to_screen({vis.x_min, y});
    doc.line({plot.x, p.y}, {plot.x + plot.width, p.y}, Style::line("#e4e4e4", 0.8));
    doc.line({plot.x - 4, p.y}, {plot.x, p.y}, Style::line("#444"));
    doc.text({plot.x - 6, p.y + 3.5}, tick_label(y, ystep), ytick);
  }

  if (!title.empty()) {
    doc.text({plot.x, area.y + 18}, title, {13.0, "#111", Anchor::Start, true});
  }
  if (!x_label.empty()) {
    doc.text({plot.x + 0.5 * plot.width, plot.y + plot.height + 34}, x_label,
             {11.0, "#333", Anchor::Middle});
  }
  if (!y_label.empty()) {
    doc.text({area.x + 14, plot.y + 0.5 * plot.height}, y_label,
             {11.0, "#333", Anchor::Middle, false, -90.0});
  }

  // Data, clipped to the plotting area.
  const std::string clip = doc.add_clip_rect(plot);
  doc.begin_group("", nullptr, clip);
  if (underlay) underlay(doc, view);
  for (const auto& band : bands) {
    const Vec2 a = view.to_screen({std::min(band.x0, band.x1), vis.y_max});
    const Vec2 c = view.to_screen({std::max(band.x0, band.x1), vis.y_min});
    doc.rect({a.x, a.y, c.x - a.x, c.y - a.y}, Style::filled(band.fill, "none", 1.0, band.opacity));
  }
  for (const auto& h : hlines) {
    const Vec2 a = view.to_screen({vis.x_min, h.y}), c = view.to_screen({vis.x_max, h.y});
    doc.line(a, c, Style::line(h.colour, 1.0, "5 4"));
    // Labelled at the left end: the legend sits top-right.
    // Above the line, or below it when the line runs along the top of the area.
    const double ly = a.y - plot.y < 14.0 ? a.y + 11.0 : a.y - 3.0;
    if (!h.label.empty()) doc.text({a.x + 4, ly}, h.label, {9.0, h.colour, Anchor::Start});
  }
  for (const auto& s : series) {
    if (s.markers) {
      for (const auto& p : s.points) doc.circle(view, p, 2.0, Style::filled(s.colour));
    } else {
      doc.polyline(view, s.points, Style::line(s.colour, s.width, s.dash));
    }
  }
  doc.end_group();

  // Legend: top-right inside the plot, one row per named series.
  if (legend) {
    std::vector<const Series*> named;
    for (const auto& s : series) {
      if (!s.name.empty()) named.push_back(&s);
    }
    if (!named.empty()) {
      std::size_t longest = 0;
      for (const auto* s : named) longest = std::max(longest, s->name.size());
      const double w = 34.0 + 6.2 * static_cast<double>(longest), row = 15.0;
      const double x0 = plot.x + plot.width - w - 6, y0 = plot.y + 6;
      doc.rect({x0, y0, w, row * static_cast<double>(named.size()) + 6},
               Style::filled("#ffffff", "#bbb", 0.8, 0.9));
      for (std::size_t i = 0; i < named.size(); ++i) {
        const double y = y0 + 11 + row * static_cast<double>(i);
        doc.line({x0 + 6, y - 3}, {x0 + 24, y - 3},
                 Style::line(named[i]->colour, 2.0, named[i]->dash));
        doc.text({x0 + 28, y}, named[i]->name, {10.0, "#222"});
      }
    }
  }
  doc.end_group();
  return view;
}

}  // namespace dockpilot::svg
