#include "io/SimulationJson.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "dockpilot/control/PathFollowingMetrics.hpp"
#include "io/VehicleJson.hpp"

namespace dockpilot::io {

using nlohmann::json;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMaxCoord = 1e5;    // [m] any world coordinate
constexpr double kMaxAngle = 100.0;  // [rad] any heading (radians, not degrees)
constexpr std::size_t kMaxSamples = 2000000;

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

const NumberRange kCoord = NumberRange::any(kMaxCoord, "m");
const NumberRange kAngle = NumberRange::any(kMaxAngle, "rad");

// ------------------------------------------------------------------------------------------
// Path

struct Cursor {
  double x, y, heading;
};

Cursor parse_start(ObjectReader& r) {
  Cursor c{0.0, 0.0, 0.0};
  if (r.has("start")) {
    const auto s = r.number_array("start", 2, kCoord);
    c.x = s[0];
    c.y = s[1];
  } else {
    r.optional("start");
  }
  c.heading = r.number_or("heading", 0.0, kAngle);
  return c;
}

double parse_ds(ObjectReader& r) {
  return r.number_or("ds", 0.05, NumberRange::between(0.001, 1.0, "m"));
}

void check_sample_count(const ObjectReader& r, const std::string& field, double length, double ds) {
  if (length / ds > static_cast<double>(kMaxSamples)) {
    throw ValidationError(r.pointer(field), "path of " + fmt(length) + " m at ds " + fmt(ds) +
                                           " m needs more than " + std::to_string(kMaxSamples) +
                                           " samples; increase ds");
  }
}

/// Appends a straight piece or arc (curvature k) of the given length, sampled at about ds.
/// The first sample of the piece is written only when `samples` is empty (it equals the last
/// sample of the previous piece, apart from the curvature, which switches there).
void append_piece(std::vector<PathSample>& samples, Cursor& c, double length, double k, double ds) {
  const int n = std::max(1, static_cast<int>(std::ceil(length / ds - 1e-9)));
  const double step = length / n;
  const double s0 = samples.empty() ? 0.0 : samples.back().s;
  if (samples.empty()) {
    samples.push_back({c.x, c.y, c.heading, k, 0.0});
  } else {
    samples.back().curvature = k;  // the junction belongs to the new piece
  }
  const double x0 = c.x, y0 = c.y, h0 = c.heading;
  for (int i = 1; i <= n; ++i) {
    const double s = step * i;
    double x, y;
    if (std::abs(k) < 1e-12) {
      x = x0 + s * std::cos(h0);
      y = y0 + s * std::sin(h0);
    } else {
      // Exact arc: centre at distance 1/k to the left of the start.
      x = x0 + (std::sin(h0 + k * s) - std::sin(h0)) / k;
      y = y0 - (std::cos(h0 + k * s) - std::cos(h0)) / k;
    }
    samples.push_back({x, y, h0 + k * s, k, s0 + s});
  }
  c = {samples.back().x, samples.back().y, samples.back().heading};
}

ReferencePath parse_samples(ObjectReader& r) {
  const json& arr = r.required("samples");
  const std::string p = r.pointer("samples");
  if (!arr.is_array()) throw ValidationError(p, "must be an array, got " + json_type_name(arr));
  if (arr.size() < 2) throw ValidationError(p, "needs at least 2 samples");
  if (arr.size() > kMaxSamples)
    throw ValidationError(p, "more than " + std::to_string(kMaxSamples) + " samples");
  std::vector<PathSample> out;
  out.reserve(arr.size());
  for (std::size_t i = 0; i < arr.size(); ++i) {
    ObjectReader e(arr[i], pointer_join(p, i));
    PathSample s;
    s.x = e.number("x", kCoord);
    s.y = e.number("y", kCoord);
    s.heading = e.number("heading", kAngle);
    s.curvature = e.number("curvature", NumberRange::any(100.0, "1/m"));
    e.finish();
    if (!out.empty()) {
      const PathSample& q = out.back();
      const double d = std::hypot(s.x - q.x, s.y - q.y);
      if (!(d > 1e-6)) {
        throw ValidationError(e.pointer(),
                         "coincides with the previous sample (arc length must increase)");
      }
      s.s = q.s + d;
      // A heading that disagrees with the geometry is almost always degrees for radians or the
      // body heading instead of the direction of travel in reverse: refuse it.
      const double chord = std::atan2(s.y - q.y, s.x - q.x);
      const double dev = std::abs(wrap_angle(q.heading - chord));
      if (dev > kPi / 4) {
        throw ValidationError(pointer_join(pointer_join(p, i - 1), "heading"),
                         "differs by " + fmt(dev) +
                             " rad from the direction to the next sample (headings are radians "
                             "along the direction of travel)");
      }
    }
    out.push_back(s);
  }
  return ReferencePath(std::move(out));
}

ReferencePath parse_polyline(ObjectReader& r, double ds) {
  const json& arr = r.required("points");
  const std::string p = r.pointer("points");
  if (!arr.is_array()) throw ValidationError(p, "must be an array, got " + json_type_name(arr));
  if (arr.size() < 2) throw ValidationError(p, "needs at least 2 points");
  std::vector<std::pair<double, double>> pts;
  double length = 0.0;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string pi = pointer_join(p, i);
    if (!arr[i].is_array() || arr[i].size() != 2) throw ValidationError(pi, "must be [x, y]");
    const double x = check_number(arr[i][0], pointer_join(pi, 0), kCoord);
    const double y = check_number(arr[i][1], pointer_join(pi, 1), kCoord);
    if (!pts.empty()) {
      const double d = std::hypot(x - pts.back().first, y - pts.back().second);
      if (!(d > 1e-6)) throw ValidationError(pi, "coincides with the previous point");
      length += d;
    }
    pts.emplace_back(x, y);
  }
  check_sample_count(r, "points", length, ds);
  // Straight pieces between the points; corners are not rounded (heading jumps there and the
  // curvature stays 0: use "segments" for arcs).
  std::vector<PathSample> out;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double dx = pts[i + 1].first - pts[i].first, dy = pts[i + 1].second - pts[i].second;
    Cursor c{pts[i].first, pts[i].second, std::atan2(dy, dx)};
    if (!out.empty()) out.back().heading = c.heading;
    append_piece(out, c, std::hypot(dx, dy), 0.0, ds);
  }
  return ReferencePath(std::move(out));
}

ReferencePath parse_segments(ObjectReader& r, Cursor c, double ds) {
  const json& arr = r.required("segments");
  const std::string p = r.pointer("segments");
  if (!arr.is_array()) throw ValidationError(p, "must be an array, got " + json_type_name(arr));
  if (arr.empty()) throw ValidationError(p, "needs at least 1 segment");
  struct Piece {
    double length, k;
  };
  std::vector<Piece> pieces;
  double total = 0.0;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    ObjectReader e(arr[i], pointer_join(p, i));
    const std::string type = e.choice("type", {"straight", "arc"});
    if (type == "straight") {
      pieces.push_back({e.number("length", NumberRange::positive(kMaxCoord, "m")), 0.0});
    } else {
      const double radius = e.number("radius", NumberRange::any(kMaxCoord, "m"));
      if (!(std::abs(radius) >= 0.5)) {
        throw ValidationError(e.pointer("radius"), "|radius| must be >= 0.5 m (> 0 turns left)");
      }
      const double angle = e.number("angle", NumberRange::positive(4 * kPi, "rad"));
      pieces.push_back({angle * std::abs(radius), 1.0 / radius});
    }
    e.finish();
    total += pieces.back().length;
  }
  check_sample_count(r, "segments", total, ds);
  std::vector<PathSample> out;
  for (const auto& piece : pieces) append_piece(out, c, piece.length, piece.k, ds);
  return ReferencePath(std::move(out));
}

ReferencePath parse_path(const json& j, std::string& type_out) {
  ObjectReader r(j, "/path");
  ReferencePath path;
  if (r.has("samples") && !r.has("type")) {
    type_out = "samples";
    path = parse_samples(r);
    r.finish();
    return path;
  }
  const std::string type =
      r.choice("type", {"samples", "straight", "arc", "figure_eight", "polyline", "segments"});
  type_out = type;
  if (type == "samples") {
    path = parse_samples(r);
  } else if (type == "straight") {
    const Cursor c = parse_start(r);
    const double length = r.number("length", NumberRange::positive(kMaxCoord, "m"));
    const double ds = parse_ds(r);
    check_sample_count(r, "length", length, ds);
    path = paths::straight(c.x, c.y, c.heading, length, ds);
  } else if (type == "arc") {
    const Cursor c = parse_start(r);
    const double radius = r.number("radius", NumberRange::any(kMaxCoord, "m"));
    if (!(std::abs(radius) >= 0.5)) {
      throw ValidationError(r.pointer("radius"), "|radius| must be >= 0.5 m (> 0 turns left)");
    }
    const bool has_len = r.has("length"), has_angle = r.has("angle");
    if (has_len == has_angle) {
      throw ValidationError(r.pointer(has_len ? "angle" : "length"),
                       "give exactly one of length [m] and angle [rad]");
    }
    const double length =
        has_len ? r.number("length", NumberRange::positive(kMaxCoord, "m"))
                : r.number("angle", NumberRange::positive(4 * kPi, "rad")) * std::abs(radius);
    r.optional(has_len ? "angle" : "length");
    const double ds = parse_ds(r);
    check_sample_count(r, has_len ? "length" : "angle", length, ds);
    path = paths::arc(c.x, c.y, c.heading, radius, length, ds);
  } else if (type == "figure_eight") {
    const double radius = r.number("radius", NumberRange::between(0.5, 1e4, "m"));
    const double ds = parse_ds(r);
    check_sample_count(r, "radius", 4 * kPi * radius, ds);
    path = paths::figure_eight(radius, ds);
  } else if (type == "polyline") {
    const double ds = parse_ds(r);
    path = parse_polyline(r, ds);
  } else {  // segments
    const Cursor c = parse_start(r);
    const double ds = parse_ds(r);
    path = parse_segments(r, c, ds);
  }
  r.finish();
  return path;
}

// ------------------------------------------------------------------------------------------
// Controller

template <class Params>
struct GainField {
  const char* name;
  double Params::*field;
  NumberRange range;
};

using FwdGain = GainField<ForwardPurePursuitParams>;
using RevGain = GainField<ReversePurePursuitLqParams>;
using FP = ForwardPurePursuitParams;
using RP = ReversePurePursuitLqParams;

const std::vector<FwdGain>& forward_gains() {
  static const std::vector<FwdGain> f = {
      {"k_s", &FP::k_s, NumberRange::non_negative(1e4)},
      {"k_v", &FP::k_v, NumberRange::non_negative(100.0, "s")},
      {"k_e", &FP::k_e, NumberRange::non_negative(100.0)},
      {"L_l", &FP::L_l, NumberRange::positive(200.0, "m")},
      {"L_u", &FP::L_u, NumberRange::positive(200.0, "m")},
      {"area_factor_min", &FP::area_factor_min, NumberRange::any(100.0)},
      {"area_factor_max", &FP::area_factor_max, NumberRange::any(100.0)},
      {"guard_fraction", &FP::guard_fraction, {0.0, 1.0, true, false, ""}},
      {"guard_rate", &FP::guard_rate, NumberRange::positive(100.0, "1/m")},
  };
  return f;
}

const std::vector<RevGain>& reverse_gains() {
  static const std::vector<RevGain> f = {
      {"k_L", &RP::k_L, NumberRange::non_negative(100.0, "1/m")},
      {"k_gamma", &RP::k_gamma, NumberRange::non_negative(100.0, "m")},
      {"k_p", &RP::k_p, NumberRange::non_negative(100.0, "1/m")},
      {"Q_l", &RP::Q_l, NumberRange::non_negative(1e4)},
      {"Q_u", &RP::Q_u, NumberRange::non_negative(1e4)},
      {"k_v", &RP::k_v, NumberRange::non_negative(100.0, "s")},
      {"k_e", &RP::k_e, NumberRange::non_negative(100.0)},
      {"L_l", &RP::L_l, NumberRange::positive(200.0, "m")},
      {"L_u", &RP::L_u, NumberRange::positive(200.0, "m")},
      {"gamma_ref_fraction", &RP::gamma_ref_fraction, {0.0, 1.0, true, false, ""}},
      {"gamma_rate_feedforward", &RP::gamma_rate_feedforward, NumberRange::between(0.0, 1.0)},
      {"ff_tau", &RP::ff_tau, NumberRange::positive(10.0, "s")},
  };
  return f;
}

bool is_gain_of(const char* name, bool forward) {
  if (forward) {
    for (const auto& f : forward_gains()) {
      if (std::string(f.name) == name) return true;
    }
    return false;
  }
  for (const auto& f : reverse_gains()) {
    if (std::string(f.name) == name) return true;
  }
  return std::string(name) == "constant_q";
}

template <class Params>
void read_gains(ObjectReader& gr, const std::vector<GainField<Params>>& fields, Params& p) {
  for (const auto& f : fields) p.*f.field = gr.number_or(f.name, p.*f.field, f.range);
}

ControllerSpec parse_controller(const json& j) {
  ObjectReader r(j, "/controller");
  ControllerSpec spec;
  const std::string type = r.choice("type", {"forward_pure_pursuit", "reverse_pure_pursuit_lq"});
  spec.type = type == "forward_pure_pursuit" ? ControllerType::ForwardPurePursuit
                                             : ControllerType::ReversePurePursuitLq;
  const bool fwd = spec.type == ControllerType::ForwardPurePursuit;
  if (const json* g = r.optional("gains")) {
    ObjectReader gr(*g, r.pointer("gains"));
    // A gain of the other controller is a mistake worth naming, not an "unknown field".
    if (g->is_object()) {
      for (const auto& item : g->items()) {
        if (!is_gain_of(item.key().c_str(), fwd) && is_gain_of(item.key().c_str(), !fwd)) {
          throw ValidationError(gr.pointer(item.key()), "is not a gain of " + type);
        }
      }
    }
    double L_l = 0.0, L_u = 0.0;
    if (fwd) {
      read_gains(gr, forward_gains(), spec.forward);
      L_l = spec.forward.L_l;
      L_u = spec.forward.L_u;
      if (!(spec.forward.area_factor_min <= spec.forward.area_factor_max)) {
        throw ValidationError(gr.pointer("area_factor_max"), "must be >= area_factor_min");
      }
    } else {
      read_gains(gr, reverse_gains(), spec.reverse);
      L_l = spec.reverse.L_l;
      L_u = spec.reverse.L_u;
      if (gr.has("constant_q")) {
        spec.reverse.constant_q = gr.number("constant_q", NumberRange::positive(1e4));
      } else {
        gr.optional("constant_q");
      }
      if (!(spec.reverse.Q_l <= spec.reverse.Q_u)) {
        throw ValidationError(gr.pointer("Q_u"), "must be >= Q_l (" + fmt(spec.reverse.Q_l) + ")");
      }
    }
    gr.finish();
    if (!(L_l <= L_u)) throw ValidationError(gr.pointer("L_u"), "must be >= L_l (" + fmt(L_l) + " m)");
  }
  r.finish();
  return spec;
}

// ------------------------------------------------------------------------------------------
// Plant, stop, output

PlantOptions parse_plant(const json* j) {
  if (j == nullptr) return PlantOptions{};
  ObjectReader r(*j, "/plant");
  const std::string preset = r.choice_or("preset", "kinematic", {"kinematic", "lagged"});
  PlantOptions o = preset == "lagged" ? PlantOptions::lagged() : PlantOptions{};
  o.dt = r.number_or("dt", o.dt, NumberRange::between(1e-4, 0.1, "s"));
  o.steering_rate_limit = r.boolean_or("steering_rate_limit", o.steering_rate_limit);
  o.steering_lag_tau =
      r.number_or("steering_lag_tau", o.steering_lag_tau, NumberRange::non_negative(5.0, "s"));
  o.dead_time = r.number_or("dead_time", o.dead_time, NumberRange::non_negative(2.0, "s"));
  o.speed_lag_tau =
      r.number_or("speed_lag_tau", o.speed_lag_tau, NumberRange::non_negative(10.0, "s"));
  o.pose_noise_std =
      r.number_or("pose_noise_std", o.pose_noise_std, NumberRange::non_negative(5.0, "m"));
  o.heading_noise_std =
      r.number_or("heading_noise_std", o.heading_noise_std, NumberRange::non_negative(1.0, "rad"));
  o.seed = r.uint_or("seed", o.seed);
  o.understeer_gradient = r.number_or("understeer_gradient", o.understeer_gradient,
                                      NumberRange::non_negative(1.0, "s^2/m"));
  o.wheel_slip = r.number_or("wheel_slip", o.wheel_slip, {0.0, 0.5, false, false, ""});
  r.finish();
  return o;
}

StopConditions parse_stop(const json& j, double dt) {
  ObjectReader r(j, "/stop");
  StopConditions s;
  s.duration = r.number("duration", NumberRange::positive(36000.0, "s"));
  if (s.duration / dt > 2e7) {
    throw ValidationError(r.pointer("duration"),
                     "more than 2e7 plant steps; shorten it or raise /plant/dt");
  }
  s.at_path_end = r.boolean_or("at_path_end", s.at_path_end);
  s.max_lateral_error =
      r.number_or("max_lateral_error", s.max_lateral_error, NumberRange::positive(1e3, "m"));
  r.finish();
  return s;
}

OutputOptions parse_output(const json* j) {
  OutputOptions o;
  if (j == nullptr) return o;
  ObjectReader r(*j, "/output");
  o.sample_period = r.number_or("sample_period", o.sample_period, NumberRange::positive(60.0, "s"));
  o.footprints =
      static_cast<int>(r.uint_or("footprints", static_cast<std::uint64_t>(o.footprints), 100));
  r.finish();
  return o;
}

// ------------------------------------------------------------------------------------------
// Initial state

void parse_initial(const json& j, SimulationInput& in) {
  ObjectReader r(j, "/initial_state");
  const int forms = int(r.has("P")) + int(r.has("truck_axle")) + int(r.has("errors"));
  if (forms != 1) {
    throw ValidationError(r.pointer(), forms == 0 ? "needs one of P, truck_axle or errors"
                                             : "give only one of P, truck_axle and errors");
  }
  const VehicleParams& vp = in.vehicle;
  std::string field;
  if (r.has("P")) {
    field = r.pointer("P");
    const auto p = r.number_array("P", 4, kCoord);
    for (int i = 0; i < 2; ++i) check_number(p[i], pointer_join(field, i), kAngle);
    in.initial = {p[0], p[1], p[2], p[3]};
  } else if (r.has("truck_axle")) {
    field = r.pointer("truck_axle");
    const auto p = r.number_array("truck_axle", 4, kCoord);
    for (int i = 0; i < 2; ++i) check_number(p[i], pointer_join(field, i), kAngle);
    in.initial = to_trailer_axle(TruckAxleState{p[0], p[1], p[2], p[3]}, vp);
  } else {
    // Errors [beta~, delta~, e_lat] relative to the path start, as in Table 6.8: attitude
    // relative to the steady-state attitude of the start sample, guidance point e_lat left.
    field = r.pointer("errors");
    ObjectReader e = r.object("errors");
    const double eb = e.number_or("beta", 0.0, NumberRange::any(kPi, "rad"));
    const double ed = e.number_or("delta", 0.0, NumberRange::any(kPi, "rad"));
    const double el = e.number_or("lateral", 0.0, NumberRange::any(1e3, "m"));
    e.finish();
    in.initial =
        to_trailer_axle(state_from_path_error(in.path, 0.0, in.direction, vp, eb, ed, el), vp);
  }
  in.initial_steering =
      r.number_or("steering", 0.0, NumberRange::between(-vp.alpha_max, vp.alpha_max, "rad"));
  r.finish();

  const double gamma = hitch_angle(in.initial.beta, in.initial.delta);
  if (std::abs(gamma) > vp.gamma_max) {
    throw ValidationError(field, "hitch angle beta - delta = " + fmt(gamma) +
                                " rad is beyond gamma_max " + fmt(vp.gamma_max) +
                                " rad (a jackknifed start)");
  }
}

}  // namespace

const char* controller_type_name(ControllerType t) {
  return t == ControllerType::ForwardPurePursuit ? "forward_pure_pursuit"
                                                 : "reverse_pure_pursuit_lq";
}

const char* direction_name(Direction d) {
  return d == Direction::Forward ? "forward" : "reverse";
}

SimulationInput parse_simulation_input(const json& doc) {
  ObjectReader r(doc, "");
  SimulationInput in;
  r.optional("$schema");
  if (const json* d = r.optional("description"); d != nullptr && !d->is_string()) {
    throw ValidationError(r.pointer("description"), "must be a string");
  }
  if (const json* v = r.optional("vehicle"))
    in.vehicle = vehicle_from_json(*v, "/vehicle", MissingFields::UseDefaults);
  in.direction = r.choice("direction", {"forward", "reverse"}) == "forward" ? Direction::Forward
                                                                            : Direction::Reverse;
  in.path = parse_path(r.required("path"), in.path_type);
  in.controller = parse_controller(r.required("controller"));
  const bool fwd_ctrl = in.controller.type == ControllerType::ForwardPurePursuit;
  if (fwd_ctrl != (in.direction == Direction::Forward)) {
    throw ValidationError("/controller/type", std::string(controller_type_name(in.controller.type)) +
                                             " cannot drive /direction \"" +
                                             direction_name(in.direction) + "\"");
  }
  in.speed = r.number("speed", NumberRange::any(10.0, "m/s"));
  if (in.direction == Direction::Reverse && !(in.speed < 0.0)) {
    throw ValidationError(r.pointer("speed"), "must be negative when /direction is \"reverse\" (got " +
                                             fmt(in.speed) + " m/s)");
  }
  if (in.direction == Direction::Forward && !(in.speed > 0.0)) {
    throw ValidationError(r.pointer("speed"), "must be positive when /direction is \"forward\" (got " +
                                             fmt(in.speed) + " m/s)");
  }
  in.plant = parse_plant(r.optional("plant"));
  in.stop = parse_stop(r.required("stop"), in.plant.dt);
  in.output = parse_output(r.optional("output"));
  parse_initial(r.required("initial_state"), in);
  r.finish();
  return in;
}

SimulationInput load_simulation_input(const std::string& path) {
  return parse_simulation_input(read_json_file(path));
}

}  // namespace dockpilot::io

namespace dockpilot::io {

namespace {

json pose_json(double x, double y, double heading) {
  return {{"x", x}, {"y", y}, {"heading", heading}};
}

}  // namespace

std::unique_ptr<PathFollowingController> make_controller(const SimulationInput& in) {
  if (in.controller.type == ControllerType::ForwardPurePursuit) {
    return std::make_unique<ForwardPurePursuit>(in.vehicle, in.controller.forward);
  }
  return std::make_unique<ReversePurePursuitLq>(in.vehicle, in.controller.reverse);
}

SimulationOptions simulation_options(const SimulationInput& in) {
  SimulationOptions o;
  o.speed = in.speed;
  o.max_time = in.stop.duration;
  o.stop_at_path_end = in.stop.at_path_end;
  o.max_lateral_error = in.stop.max_lateral_error;
  o.start_s = 0.0;  // every input form places the guidance point at the path start
  o.record_trajectory = true;
  o.record_every =
      std::max(1, static_cast<int>(std::lround(in.output.sample_period / in.plant.dt)));
  o.plant = in.plant;
  return o;
}

json simulation_output_json(const SimulationInput& in, const SimulationResult& r) {
  const auto& m = r.metrics;
  const bool failed = r.status == RunStatus::Jackknife || r.status == RunStatus::Diverged ||
                      r.status == RunStatus::Timeout;
  json out;
  out["format_version"] = 1;
  out["status"] = to_string(r.status);
  out["failed"] = failed;
  out["parking_success"] = !failed && m.parking_success();
  out["input"] = {{"direction", direction_name(in.direction)},
                  {"controller", controller_type_name(in.controller.type)},
                  {"path_type", in.path_type},
                  {"path_length_m", in.path.length()},
                  {"speed_mps", in.speed},
                  {"duration_s", in.stop.duration},
                  {"plant",
                   {{"dt_s", in.plant.dt},
                    {"steering_rate_limit", in.plant.steering_rate_limit},
                    {"steering_lag_tau_s", in.plant.steering_lag_tau},
                    {"dead_time_s", in.plant.dead_time},
                    {"speed_lag_tau_s", in.plant.speed_lag_tau},
                    {"pose_noise_std_m", in.plant.pose_noise_std},
                    {"heading_noise_std_rad", in.plant.heading_noise_std},
                    {"seed", in.plant.seed},
                    {"understeer_gradient_s2_m", in.plant.understeer_gradient},
                    {"wheel_slip", in.plant.wheel_slip}}}};
  out["vehicle"] = vehicle_to_json(in.vehicle);
  out["metrics"] = {{"duration_s", m.duration},
                    {"iae_lat", m.iae_lat},
                    {"mae_lat_m", m.mae_lat},
                    {"mo_lat_m", m.mo_lat},
                    {"mo_lat_after_rise_m", m.mo_lat_after_rise},
                    {"ef_lat_m", m.ef_lat},
                    {"ef_beta_rad", m.ef_beta},
                    {"ef_delta_rad", m.ef_delta},
                    {"converged", m.converged},
                    {"t_converge_s", m.converged ? json(m.t_converge) : json(nullptr)},
                    {"ess_lat_m", m.ess_lat},
                    {"max_abs_gamma_rad", m.max_abs_gamma},
                    {"max_abs_steering_rad", m.max_abs_steering},
                    {"max_abs_steering_rate_rad_s", m.max_abs_steering_rate}};

  const TruckAxleState& f = r.final_state;
  const TrailerAxleState ft = to_trailer_axle(f, in.vehicle);
  out["final"] = {{"truck", pose_json(f.x, f.y, f.beta)},
                  {"trailer", pose_json(ft.x, ft.y, ft.delta)},
                  {"gamma", hitch_angle(f.beta, f.delta)}};

  // The path, decimated to at most ~2000 points (plots only; the input defines it exactly).
  const auto& ps = in.path.samples();
  const std::size_t stride = std::max<std::size_t>(1, ps.size() / 2000);
  json px = json::array(), py = json::array();
  for (std::size_t i = 0; i < ps.size(); i += stride) {
    px.push_back(ps[i].x);
    py.push_back(ps[i].y);
  }
  if ((ps.size() - 1) % stride != 0) {
    px.push_back(ps.back().x);
    py.push_back(ps.back().y);
  }
  out["path"] = {{"x", std::move(px)}, {"y", std::move(py)}};

  // Trajectory as columns: compact and directly plottable.
  json t = json::array(), tx = json::array(), ty = json::array(), tb = json::array();
  json rx = json::array(), ry = json::array(), rd = json::array();
  json gamma = json::array(), steer = json::array(), cmd = json::array(), speed = json::array();
  json elat = json::array(), s = json::array(), gref = json::array(), q = json::array();
  json ld = json::array();
  for (const auto& p : r.trajectory) {
    const TrailerAxleState tr = to_trailer_axle(p.state, in.vehicle);
    t.push_back(p.t);
    tx.push_back(p.state.x);
    ty.push_back(p.state.y);
    tb.push_back(p.state.beta);
    rx.push_back(tr.x);
    ry.push_back(tr.y);
    rd.push_back(p.state.delta);
    gamma.push_back(p.gamma);
    steer.push_back(p.steering);
    cmd.push_back(p.steering_cmd);
    speed.push_back(p.v);
    elat.push_back(p.lateral_error);
    s.push_back(p.s);
    gref.push_back(p.gamma_ref);
    q.push_back(p.q);
    ld.push_back(p.lookahead);
  }
  out["trajectory"] = {{"t", std::move(t)},
                       {"truck", {{"x", std::move(tx)}, {"y", std::move(ty)}, {"heading", tb}}},
                       {"trailer", {{"x", std::move(rx)}, {"y", std::move(ry)}, {"heading", rd}}},
                       {"beta", tb},
                       {"delta", rd},
                       {"gamma", std::move(gamma)},
                       {"steering", std::move(steer)},
                       {"steering_cmd", std::move(cmd)},
                       {"v", std::move(speed)},
                       {"e_lat", std::move(elat)},
                       {"s", std::move(s)},
                       {"gamma_ref", std::move(gref)},
                       {"q", std::move(q)},
                       {"lookahead", std::move(ld)}};
  return out;
}

}  // namespace dockpilot::io
