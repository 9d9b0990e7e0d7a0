#include "io/SimulationJson.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dockpilot::io {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;

json reverse_doc() {
  return json::parse(R"({
    "vehicle": {"L1": 9.0, "L2": 3.6, "H": 0.6},
    "direction": "reverse",
    "path": {"type": "straight", "start": [0, 0], "heading": 3.141592653589793, "length": 60},
    "initial_state": {"errors": {"beta": 0.05, "delta": 0.02, "lateral": 1.5}},
    "controller": {"type": "reverse_pure_pursuit_lq"},
    "speed": -1.39,
    "stop": {"duration": 60}
  })");
}

json forward_doc() {
  json j = reverse_doc();
  j["direction"] = "forward";
  j["path"]["heading"] = 0.0;
  j["controller"]["type"] = "forward_pure_pursuit";
  j["speed"] = 2.78;
  return j;
}

TEST(SimulationJson, ReverseErrorsPlaceTheTrailerAxleBesideThePathStart) {
  const SimulationInput in = parse_simulation_input(reverse_doc());
  EXPECT_EQ(in.direction, Direction::Reverse);
  EXPECT_EQ(in.controller.type, ControllerType::ReversePurePursuitLq);
  EXPECT_DOUBLE_EQ(in.speed, -1.39);
  EXPECT_NEAR(in.path.length(), 60.0, 1e-9);
  // The path runs towards -x; reversing along it the bodies face +x.
  EXPECT_NEAR(wrap_angle(in.initial.beta - 0.05), 0.0, 1e-12);
  EXPECT_NEAR(wrap_angle(in.initial.delta - 0.02), 0.0, 1e-12);
  // Lateral error measured by the path itself: +1.5 m (left of the direction of travel, -y).
  const PathProjection p = in.path.project_global(in.initial.x, in.initial.y);
  EXPECT_NEAR(p.lateral_error, 1.5, 1e-9);
  EXPECT_NEAR(in.initial.y, -1.5, 1e-9);
  EXPECT_NEAR(in.initial.x, 0.0, 1e-9);
  // Defaults: Table 5.1/5.2 and the kinematic plant.
  EXPECT_DOUBLE_EQ(in.vehicle.alpha_max, 0.68);
  EXPECT_DOUBLE_EQ(in.controller.reverse.k_L, 0.55);
  EXPECT_DOUBLE_EQ(in.controller.reverse.Q_u, 11.0);
  EXPECT_DOUBLE_EQ(in.plant.dt, 0.01);
  EXPECT_DOUBLE_EQ(in.plant.dead_time, 0.0);
  EXPECT_TRUE(in.stop.at_path_end);
  EXPECT_DOUBLE_EQ(in.stop.duration, 60.0);
}

TEST(SimulationJson, ForwardErrorsPlaceTheTruckAxle) {
  const SimulationInput in = parse_simulation_input(forward_doc());
  const TruckAxleState t = to_truck_axle(in.initial, in.vehicle);
  EXPECT_NEAR(t.x, 0.0, 1e-9);
  EXPECT_NEAR(t.y, 1.5, 1e-9);  // left of +x is +y
  EXPECT_NEAR(t.beta, 0.05, 1e-12);
}

TEST(SimulationJson, AbsoluteStatesAndPlantPreset) {
  json j = reverse_doc();
  j["initial_state"] = json::parse(R"({"P": [0.1, 0.0, 5.0, -2.0], "steering": 0.2})");
  j["plant"] = json::parse(
      R"({"preset": "lagged", "dead_time": 0.05, "seed": 7, "understeer_gradient": 0.01})");
  j["gains"] = nullptr;
  j.erase("gains");
  SimulationInput in = parse_simulation_input(j);
  EXPECT_DOUBLE_EQ(in.initial.x, 5.0);
  EXPECT_DOUBLE_EQ(in.initial.beta, 0.1);
  EXPECT_DOUBLE_EQ(in.initial_steering, 0.2);
  EXPECT_DOUBLE_EQ(in.plant.steering_lag_tau, 0.2);  // from the preset
  EXPECT_DOUBLE_EQ(in.plant.dead_time, 0.05);        // overridden
  EXPECT_EQ(in.plant.seed, 7u);
  EXPECT_DOUBLE_EQ(in.plant.understeer_gradient, 0.01);

  j["initial_state"] = json::parse(R"({"truck_axle": [0.0, 0.0, 10.0, 0.0]})");
  in = parse_simulation_input(j);
  // Trailer axle L1 - H behind the truck axle along +x.
  EXPECT_NEAR(in.initial.x, 10.0 + 0.6 - 9.0, 1e-12);
}

TEST(SimulationJson, PathGenerators) {
  json j = reverse_doc();
  j["initial_state"] = json::parse(R"({"errors": {}})");

  j["path"] = json::parse(R"({"type": "arc", "radius": -25, "angle": 1.5707963267948966})");
  SimulationInput in = parse_simulation_input(j);
  EXPECT_NEAR(in.path.length(), 25.0 * kPi / 2, 1e-6);
  EXPECT_NEAR(in.path.samples()[10].curvature, -1.0 / 25.0, 1e-12);

  j["path"] = json::parse(R"({"type": "figure_eight", "radius": 20})");
  in = parse_simulation_input(j);
  EXPECT_NEAR(in.path.length(), 4 * kPi * 20, 0.05);

  // Segments: 10 m straight east, a left quarter circle of radius 10, 5 m straight north.
  j["path"] = json::parse(R"({"type": "segments", "start": [1, 2], "heading": 0, "ds": 0.1,
      "segments": [{"type": "straight", "length": 10},
                   {"type": "arc", "radius": 10, "angle": 1.5707963267948966},
                   {"type": "straight", "length": 5}]})");
  in = parse_simulation_input(j);
  const auto& s = in.path.samples();
  EXPECT_NEAR(in.path.length(), 15.0 + 5 * kPi, 1e-9);
  EXPECT_NEAR(s.back().x, 1.0 + 10.0 + 10.0, 1e-9);
  EXPECT_NEAR(s.back().y, 2.0 + 10.0 + 5.0, 1e-9);
  EXPECT_NEAR(s.back().heading, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(in.path.at(12.0).curvature, 0.1);
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double chord = std::hypot(s[i].x - s[i - 1].x, s[i].y - s[i - 1].y);
    EXPECT_LE(chord, 0.1 + 1e-9);
    EXPECT_NEAR(s[i].s - s[i - 1].s, chord, 1e-4);  // arc length ~ chord at ds 0.1, R 10
  }

  j["path"] = json::parse(R"({"type": "polyline", "points": [[0, 0], [10, 0], [10, 10]]})");
  in = parse_simulation_input(j);
  EXPECT_NEAR(in.path.length(), 20.0, 1e-9);
  EXPECT_NEAR(in.path.samples().back().heading, kPi / 2, 1e-12);

  j["path"] = json::parse(R"({"samples": [{"x": 0, "y": 0, "heading": 0, "curvature": 0},
      {"x": 1, "y": 0, "heading": 0, "curvature": 0}, {"x": 3, "y": 0, "heading": 0,
      "curvature": 0}]})");
  in = parse_simulation_input(j);
  EXPECT_EQ(in.path_type, "samples");
  EXPECT_DOUBLE_EQ(in.path.samples()[2].s, 3.0);
}

struct BadCase {
  const char* what;
  const char* pointer;  // JSON pointer to modify
  json value;           // new value (discarded when erase)
  bool erase;
  const char* expect_pointer;
  const char* expect_reason;
};

TEST(SimulationJson, BadInputNamesTheFieldAndWhy) {
  const std::vector<BadCase> cases = {
      {"negative wheelbase", "/vehicle/L1", -9.0, false, "/vehicle/L1", "must be > 0"},
      {"zero wheelbase", "/vehicle/L2", 0.0, false, "/vehicle/L2", "must be > 0"},
      {"string wheelbase", "/vehicle/L2", "3.6", false, "/vehicle/L2", "must be a number"},
      {"huge hitch", "/vehicle/H", 1e9, false, "/vehicle/H", "must be in"},
      {"hitch beyond L1", "/vehicle/H", 9.5, false, "/vehicle/H", "less than L1"},
      {"steering 90 deg", "/vehicle/alpha_max", 1.6, false, "/vehicle/alpha_max", "must be in"},
      {"vehicle typo", "/vehicle/L3", 1.0, false, "/vehicle/L3", "unknown field"},
      {"footprint overhang", "/vehicle/truck", json::parse(R"({"length": 2, "rear_overhang": 3})"),
       false, "/vehicle/truck/rear_overhang", "less than length"},
      {"missing direction", "/direction", nullptr, true, "/direction", "required field is missing"},
      {"bad direction", "/direction", "sideways", false, "/direction", "unknown value"},
      {"missing path", "/path", nullptr, true, "/path", "required field is missing"},
      {"unknown path type", "/path/type", "spiral", false, "/path/type", "unknown value"},
      {"path length zero", "/path/length", 0.0, false, "/path/length", "must be > 0"},
      {"path heading degrees", "/path/heading", 180.0, false, "/path/heading", "rad"},
      {"path start wrong size", "/path/start", json::array({1}), false, "/path/start",
       "exactly 2 numbers"},
      {"too many samples", "/path",
       json::parse(R"({"type": "straight", "length": 10000, "ds": 0.001})"), false, "/path/length",
       "samples; increase ds"},
      {"unknown controller", "/controller/type", "mpc", false, "/controller/type",
       "unknown value \"mpc\""},
      {"controller for the other direction", "/controller/type", "forward_pure_pursuit", false,
       "/controller/type", "cannot drive"},
      {"gain of the other controller", "/controller/gains", json::parse(R"({"k_s": 1})"), false,
       "/controller/gains/k_s", "is not a gain of"},
      {"unknown gain", "/controller/gains", json::parse(R"({"k_x": 1})"), false,
       "/controller/gains/k_x", "unknown field"},
      {"swapped Q bounds", "/controller/gains", json::parse(R"({"Q_l": 5, "Q_u": 2})"), false,
       "/controller/gains/Q_u", "must be >= Q_l"},
      {"swapped L bounds", "/controller/gains", json::parse(R"({"L_l": 6, "L_u": 2.8})"), false,
       "/controller/gains/L_u", "must be >= L_l"},
      {"speed sign", "/speed", 1.39, false, "/speed", "must be negative when /direction"},
      {"zero speed", "/speed", 0.0, false, "/speed", "must be negative"},
      {"missing speed", "/speed", nullptr, true, "/speed", "required field is missing"},
      {"missing duration", "/stop/duration", nullptr, true, "/stop/duration", "missing"},
      {"negative duration", "/stop/duration", -1.0, false, "/stop/duration", "must be > 0"},
      {"missing initial state", "/initial_state", nullptr, true, "/initial_state", "missing"},
      {"two initial forms", "/initial_state/P", json::array({0, 0, 0, 0}), false, "/initial_state",
       "only one of"},
      {"jackknifed start", "/initial_state/errors/delta", 1.0, false, "/initial_state/errors",
       "beyond gamma_max"},
      {"steering beyond limit", "/initial_state/steering", 0.9, false, "/initial_state/steering",
       "must be in"},
      {"negative lag", "/plant", json::parse(R"({"steering_lag_tau": -0.1})"), false,
       "/plant/steering_lag_tau", "must be >= 0"},
      {"bad seed", "/plant", json::parse(R"({"seed": -1})"), false, "/plant/seed", ">= 0"},
      {"slip too large", "/plant", json::parse(R"({"wheel_slip": 0.9})"), false,
       "/plant/wheel_slip", "must be in [0, 0.5]"},
      {"bad preset", "/plant", json::parse(R"({"preset": "truckmaker"})"), false, "/plant/preset",
       "unknown value"},
      {"top-level typo", "/sped", -1.0, false, "/sped", "unknown field"},
      {"root not object", "", json::array(), false, "", "must be an object"},
  };
  for (const auto& c : cases) {
    json j = reverse_doc();
    const json::json_pointer ptr(c.pointer);
    if (c.erase) {
      j.at(ptr.parent_pointer()).erase(ptr.back());
    } else {
      j[ptr] = c.value;
    }
    try {
      (void)parse_simulation_input(j);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.pointer(), c.expect_pointer) << c.what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expect_reason), std::string::npos)
          << c.what << ": " << e.what();
    }
  }
}

TEST(SimulationJson, SampleHeadingsMustAgreeWithTheGeometry) {
  json j = reverse_doc();
  j["initial_state"] = json::parse(R"({"errors": {}})");
  // Body heading instead of the direction of travel: off by pi.
  j["path"] = json::parse(R"({"samples": [{"x": 0, "y": 0, "heading": 3.14159, "curvature": 0},
      {"x": 1, "y": 0, "heading": 3.14159, "curvature": 0}]})");
  try {
    (void)parse_simulation_input(j);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "/path/samples/0/heading");
  }
  j["path"]["samples"][1]["x"] = 0.0;
  try {
    (void)parse_simulation_input(j);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "/path/samples/1");
  }
}

}  // namespace
}  // namespace dockpilot::io

namespace dockpilot::io {
namespace {

TEST(SimulationJson, MapsToControllerAndSimulatorOptions) {
  json j = reverse_doc();
  j["controller"]["gains"] = json::parse(R"({"k_p": 2.0, "constant_q": 4.0, "L_l": 6, "L_u": 8})");
  j["output"] = json::parse(R"({"sample_period": 0.1})");
  j["stop"] = json::parse(R"({"duration": 30, "at_path_end": false, "max_lateral_error": 5})");
  const SimulationInput in = parse_simulation_input(j);
  EXPECT_DOUBLE_EQ(in.controller.reverse.k_p, 2.0);
  ASSERT_TRUE(in.controller.reverse.constant_q.has_value());
  EXPECT_DOUBLE_EQ(*in.controller.reverse.constant_q, 4.0);
  const auto c = make_controller(in);
  EXPECT_EQ(c->direction(), Direction::Reverse);
  const auto* r = dynamic_cast<const ReversePurePursuitLq*>(c.get());
  ASSERT_NE(r, nullptr);
  EXPECT_DOUBLE_EQ(r->params().L_u, 8.0);
  const SimulationOptions o = simulation_options(in);
  EXPECT_EQ(o.record_every, 10);
  EXPECT_DOUBLE_EQ(o.max_time, 30.0);
  EXPECT_FALSE(o.stop_at_path_end);
  EXPECT_DOUBLE_EQ(o.max_lateral_error, 5.0);
  EXPECT_DOUBLE_EQ(o.speed, -1.39);

  const SimulationInput f = parse_simulation_input(forward_doc());
  const auto fc = make_controller(f);
  EXPECT_EQ(fc->direction(), Direction::Forward);
  EXPECT_NE(dynamic_cast<const ForwardPurePursuit*>(fc.get()), nullptr);
}

}  // namespace
}  // namespace dockpilot::io
