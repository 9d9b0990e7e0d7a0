#include "io/VehicleJson.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "io/JsonReader.hpp"

namespace dockpilot::io {

using nlohmann::json;

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

const NumberRange kL1 = NumberRange::positive(100.0, "m");
const NumberRange kL2 = NumberRange::positive(50.0, "m");
const NumberRange kH = NumberRange::any(100.0, "m");
const NumberRange kAlphaMax{0.0, kHalfPi, true, true, "rad"};
const NumberRange kAlphaRate = NumberRange::positive(10.0, "rad/s");
const NumberRange kGammaMax{0.0, kHalfPi, true, false, "rad"};
const NumberRange kLength = NumberRange::positive(100.0, "m");
const NumberRange kWidth = NumberRange::positive(20.0, "m");
const NumberRange kOverhang = NumberRange::non_negative(100.0, "m");

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

double read(ObjectReader& r, const char* key, double fallback, const NumberRange& range,
            MissingFields missing) {
  return missing == MissingFields::Required ? r.number(key, range)
                                            : r.number_or(key, fallback, range);
}

Footprint footprint_from_json(ObjectReader r, const Footprint& d, MissingFields missing) {
  Footprint f;
  f.length = read(r, "length", d.length, kLength, missing);
  f.width = read(r, "width", d.width, kWidth, missing);
  f.rear_overhang = read(r, "rear_overhang", d.rear_overhang, kOverhang, missing);
  r.finish();
  return f;
}

void check_range(double value, const std::string& pointer, const NumberRange& r) {
  check_number(json(value), pointer, r);
}

void check_footprint(const Footprint& f, const std::string& pointer) {
  check_range(f.length, pointer + "/length", kLength);
  check_range(f.width, pointer + "/width", kWidth);
  check_range(f.rear_overhang, pointer + "/rear_overhang", kOverhang);
  if (!(f.rear_overhang < f.length)) {
    throw ValidationError(pointer + "/rear_overhang",
                          "must be less than length (" + fmt(f.length) + " m)");
  }
}

}  // namespace

json footprint_to_json(const Footprint& f) {
  return {{"length", f.length}, {"width", f.width}, {"rear_overhang", f.rear_overhang}};
}

json vehicle_to_json(const VehicleParams& v) {
  return {{"L1", v.L1},
          {"L2", v.L2},
          {"H", v.H},
          {"alpha_max", v.alpha_max},
          {"alpha_rate_max", v.alpha_rate_max},
          {"gamma_max", v.gamma_max},
          {"truck", footprint_to_json(v.truck)},
          {"trailer", footprint_to_json(v.trailer)}};
}

VehicleParams vehicle_from_json(const json& j, const std::string& pointer, MissingFields missing,
                                const VehicleParams& d) {
  ObjectReader r(j, pointer);
  VehicleParams v = d;
  v.L1 = read(r, "L1", d.L1, kL1, missing);
  v.L2 = read(r, "L2", d.L2, kL2, missing);
  v.H = read(r, "H", d.H, kH, missing);
  v.alpha_max = read(r, "alpha_max", d.alpha_max, kAlphaMax, missing);
  v.alpha_rate_max = read(r, "alpha_rate_max", d.alpha_rate_max, kAlphaRate, missing);
  v.gamma_max = read(r, "gamma_max", d.gamma_max, kGammaMax, missing);
  for (const char* body : {"truck", "trailer"}) {
    Footprint& f = std::string(body) == "truck" ? v.truck : v.trailer;
    const json* b = missing == MissingFields::Required ? &r.required(body) : r.optional(body);
    if (b != nullptr) f = footprint_from_json(ObjectReader(*b, r.pointer(body)), f, missing);
  }
  r.finish();
  check_vehicle(v, pointer);
  return v;
}

void check_vehicle(const VehicleParams& v, const std::string& pointer) {
  check_range(v.L1, pointer + "/L1", kL1);
  check_range(v.L2, pointer + "/L2", kL2);
  check_range(v.H, pointer + "/H", kH);
  if (!(std::abs(v.H) < v.L1)) {
    throw ValidationError(pointer + "/H", "|H| must be less than L1 (" + fmt(v.L1) + " m)");
  }
  check_range(v.alpha_max, pointer + "/alpha_max", kAlphaMax);
  check_range(v.alpha_rate_max, pointer + "/alpha_rate_max", kAlphaRate);
  check_range(v.gamma_max, pointer + "/gamma_max", kGammaMax);
  check_footprint(v.truck, pointer + "/truck");
  check_footprint(v.trailer, pointer + "/trailer");
}

}  // namespace dockpilot::io
