#include "io/SvgWriter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "XmlTestUtil.hpp"

namespace dockpilot::svg {
namespace {

using test::parse_xml;

std::vector<Vec2> parse_points(const std::string& s) {
  std::vector<Vec2> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) {
    const auto comma = tok.find(',');
    out.push_back({std::stod(tok.substr(0, comma)), std::stod(tok.substr(comma + 1))});
  }
  return out;
}

TEST(SvgWriter, TransformMapsWorldYUpToScreenYDown) {
  const ViewTransform v({0.0, 0.0, 10.0, 5.0}, {100.0, 50.0, 200.0, 100.0}, false);
  // Bottom-left of the world is the bottom-left of the screen rectangle.
  const Vec2 bl = v.to_screen({0.0, 0.0});
  EXPECT_DOUBLE_EQ(bl.x, 100.0);
  EXPECT_DOUBLE_EQ(bl.y, 150.0);
  const Vec2 tr = v.to_screen({10.0, 5.0});
  EXPECT_DOUBLE_EQ(tr.x, 300.0);
  EXPECT_DOUBLE_EQ(tr.y, 50.0);
  // Moving north moves up the screen.
  EXPECT_LT(v.to_screen({5.0, 4.0}).y, v.to_screen({5.0, 1.0}).y);
  // Round trip.
  const Vec2 w = v.to_world(v.to_screen({3.3, -1.7}));
  EXPECT_NEAR(w.x, 3.3, 1e-12);
  EXPECT_NEAR(w.y, -1.7, 1e-12);
}

TEST(SvgWriter, EqualAspectUsesOneScaleAndCentres) {
  // World 20 x 5 into a 400 x 400 screen: the x axis limits (20 px/m); y is widened to 20 m.
  const ViewTransform v({0.0, 0.0, 20.0, 5.0}, {0.0, 0.0, 400.0, 400.0}, true);
  EXPECT_DOUBLE_EQ(v.scale_x(), 20.0);
  EXPECT_DOUBLE_EQ(v.scale_y(), 20.0);
  EXPECT_NEAR(v.visible().y_min, -7.5, 1e-12);
  EXPECT_NEAR(v.visible().y_max, 12.5, 1e-12);
  // The world centre is the screen centre.
  const Vec2 c = v.to_screen({10.0, 2.5});
  EXPECT_NEAR(c.x, 200.0, 1e-9);
  EXPECT_NEAR(c.y, 200.0, 1e-9);
  // A 1 m square is a square on screen.
  const Vec2 a = v.to_screen({1.0, 1.0}), b = v.to_screen({2.0, 2.0});
  EXPECT_NEAR(b.x - a.x, a.y - b.y, 1e-12);
}

TEST(SvgWriter, RejectsEmptyTransform) {
  EXPECT_THROW(ViewTransform({0, 0, 0, 1}, {0, 0, 10, 10}, false), std::invalid_argument);
  EXPECT_THROW(ViewTransform({0, 0, 1, 1}, {0, 0, 0, 10}, false), std::invalid_argument);
  EXPECT_THROW(SvgDocument(0.0, 10.0), std::invalid_argument);
}

TEST(SvgWriter, EscapesTextAndAttributes) {
  EXPECT_EQ(escape_xml("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  EXPECT_EQ(escape_xml(std::string("x\x01y\tz")), "xy\tz");  // control char dropped
  EXPECT_EQ(escape_xml("\xce\xb3"), "\xce\xb3");             // UTF-8 gamma passes through

  SvgDocument doc(100, 100);
  const std::string nasty = "e_lat <m> & \"gamma\" </text><script>";
  doc.begin_group("id\"with<quote");
  doc.text({10, 10}, nasty);
  doc.title("t & t");
  doc.end_group();
  const auto r = parse_xml(doc.str());
  ASSERT_TRUE(r.ok) << r.error << "\n" << doc.str();
  const auto texts = r.root->all("text");
  ASSERT_EQ(texts.size(), 1u);
  EXPECT_EQ(texts[0]->text, nasty);  // decoded back to exactly the input
  EXPECT_TRUE(r.root->all("script").empty());
  EXPECT_EQ(r.root->all("g")[0]->attrs.at("id"), "id\"with<quote");
  EXPECT_EQ(r.root->all("title")[0]->text, "t & t");
}

TEST(SvgWriter, FormatsNumbersCompactly) {
  EXPECT_EQ(format_number(1.5), "1.5");
  EXPECT_EQ(format_number(2.0), "2");
  EXPECT_EQ(format_number(-0.001), "0");
  EXPECT_EQ(format_number(-12.346, 2), "-12.35");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "0");
  EXPECT_EQ(format_number(100.0, 0), "100");
}

TEST(SvgWriter, DocumentIsWellFormedWithExpectedStructure) {
  SvgDocument doc(640, 480);
  doc.background("#fafafa");
  const ViewTransform v({-5, -5, 5, 5}, {0, 0, 640, 480}, true);
  doc.begin_group("paths");
  doc.polyline(v, {{-4, 0}, {0, 1}, {4, 0}}, Style::line("#d62728", 2.0, "4 2"));
  doc.polygon(v, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, Style::filled("#1f77b4", "#000", 1.0, 0.5));
  doc.circle(v, {0, 0}, 3.0, Style::filled("red"));
  doc.end_group();
  doc.rect({10, 10, 50, 20}, Style::filled("none", "#333"));
  doc.line({0, 0}, {10, 10}, Style::line("#000"));
  doc.text({20, 20}, "rotated", {12.0, "#000", Anchor::Middle, true, -90.0});
  const std::string s = doc.str();

  const auto r = parse_xml(s);
  ASSERT_TRUE(r.ok) << r.error << "\n" << s;
  EXPECT_EQ(r.root->name, "svg");
  EXPECT_EQ(r.root->attrs.at("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(r.root->attrs.at("viewBox"), "0 0 640 480");
  EXPECT_EQ(r.root->all("polyline").size(), 1u);
  EXPECT_EQ(r.root->all("polygon").size(), 1u);
  EXPECT_EQ(r.root->all("circle").size(), 1u);
  EXPECT_EQ(r.root->all("rect").size(), 2u);  // background + rect
  const auto* pl = r.root->all("polyline")[0];
  EXPECT_EQ(pl->attrs.at("stroke"), "#d62728");
  EXPECT_EQ(pl->attrs.at("stroke-dasharray"), "4 2");
  EXPECT_EQ(pl->attrs.at("fill"), "none");
  // The polyline's points are the world points mapped through the transform.
  const auto pts = parse_points(pl->attrs.at("points"));
  ASSERT_EQ(pts.size(), 3u);
  const Vec2 expect = v.to_screen({0, 1});
  EXPECT_NEAR(pts[1].x, expect.x, 0.006);
  EXPECT_NEAR(pts[1].y, expect.y, 0.006);
  EXPECT_EQ(r.root->all("polygon")[0]->attrs.at("opacity"), "0.5");
  EXPECT_EQ(r.root->all("text")[0]->attrs.at("transform"), "rotate(-90 20 20)");
}

TEST(SvgWriter, NonFinitePointsSplitPolylinesAndNeverReachTheOutput) {
  SvgDocument doc(100, 100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  doc.polyline({{0, 0}, {1, 1}, {nan, 2}, {3, 3}, {4, 4}, {5, 5}}, Style::line("#000"));
  doc.polygon({{0, 0}, {1, 0}, {nan, 1}}, Style::filled("#000"));  // dropped entirely
  doc.circle({nan, 0}, 1.0, Style::filled("#000"));
  const std::string s = doc.str();
  EXPECT_EQ(s.find("nan"), std::string::npos);
  EXPECT_EQ(s.find("inf"), std::string::npos);
  const auto r = parse_xml(s);
  ASSERT_TRUE(r.ok) << r.error;
  const auto pls = r.root->all("polyline");
  ASSERT_EQ(pls.size(), 2u);
  EXPECT_EQ(parse_points(pls[0]->attrs.at("points")).size(), 2u);
  EXPECT_EQ(parse_points(pls[1]->attrs.at("points")).size(), 3u);
  EXPECT_TRUE(r.root->all("polygon").empty());
  EXPECT_TRUE(r.root->all("circle").empty());
}

TEST(SvgWriter, UnbalancedGroupsAreMisuse) {
  SvgDocument doc(10, 10);
  EXPECT_THROW(doc.end_group(), std::logic_error);
  doc.begin_group("a");
  EXPECT_THROW((void)doc.str(), std::logic_error);
  doc.end_group();
  EXPECT_NO_THROW((void)doc.str());
}

TEST(SvgWriter, NiceTicksUseOneTwoFiveSteps) {
  const auto t = nice_ticks(0.0, 10.0, 5);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 10.0);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.0);

  const auto u = nice_ticks(-0.68, 0.68, 5);
  ASSERT_GE(u.size(), 3u);
  for (double x : u) {
    EXPECT_GE(x, -0.68);
    EXPECT_LE(x, 0.68);
  }
  const double step = u[1] - u[0];
  EXPECT_NEAR(step, 0.2, 1e-12);
  // Zero is a tick exactly (no -1e-17 labels).
  bool zero = false;
  for (double x : u) zero |= (x == 0.0);
  EXPECT_TRUE(zero);
  EXPECT_TRUE(nice_ticks(std::nan(""), 1.0).empty());
  EXPECT_EQ(nice_ticks(3.0, 3.0).size(), 1u);
}

TEST(SvgWriter, PlotPanelDrawsAxesSeriesLegendAndClips) {
  SvgDocument doc(800, 300);
  PlotPanel p;
  p.area = {0, 0, 800, 300};
  p.title = "Lateral error";
  p.x_label = "t [s]";
  p.y_label = "e_lat [m]";
  Series a;
  a.name = "e_lat";
  a.colour = "#d62728";
  Series b;
  b.name = "steering";
  b.colour = "#1f77b4";
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.1 * i;
    a.points.push_back({t, std::exp(-t)});
    b.points.push_back({t, 0.5 * std::sin(t)});
  }
  p.series = {a, b};
  p.hlines = {{0.68, "alpha_max", "#888"}};
  const ViewTransform v = p.draw(doc);
  const auto r = parse_xml(doc.str());
  ASSERT_TRUE(r.ok) << r.error;

  // Every data point of both series lies inside the plotting area.
  for (const auto& s : p.series) {
    for (const auto& pt : s.points) {
      const Vec2 q = v.to_screen(pt);
      EXPECT_GE(q.x, v.screen().x - 1e-9);
      EXPECT_LE(q.x, v.screen().x + v.screen().width + 1e-9);
      EXPECT_GE(q.y, v.screen().y - 1e-9);
      EXPECT_LE(q.y, v.screen().y + v.screen().height + 1e-9);
    }
  }
  // The limit line is in range (included in the fitted bounds).
  EXPECT_GE(v.visible().y_max, 0.68);

  std::vector<std::string> texts;
  for (const auto* t : r.root->all("text")) texts.push_back(t->text);
  auto has = [&](const std::string& s) {
    return std::find(texts.begin(), texts.end(), s) != texts.end();
  };
  EXPECT_TRUE(has("Lateral error"));
  EXPECT_TRUE(has("t [s]"));
  EXPECT_TRUE(has("e_lat [m]"));
  EXPECT_TRUE(has("e_lat"));      // legend
  EXPECT_TRUE(has("steering"));   // legend
  EXPECT_TRUE(has("alpha_max"));  // reference line label
  EXPECT_TRUE(has("0"));          // a tick label
  EXPECT_TRUE(has("10"));         // the last time tick

  // The series live in a group clipped to a clipPath defined in <defs>.
  const auto clips = r.root->all("clipPath");
  ASSERT_EQ(clips.size(), 1u);
  const std::string ref = "url(#" + clips[0]->attrs.at("id") + ")";
  bool clipped_group = false;
  for (const auto* g : r.root->all("g")) {
    if (g->attrs.count("clip-path") && g->attrs.at("clip-path") == ref) {
      clipped_group = true;
      EXPECT_EQ(g->all("polyline").size(), 2u);
    }
  }
  EXPECT_TRUE(clipped_group);
}

}  // namespace
}  // namespace dockpilot::svg
