#include "io/ScenarioJson.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "io/Pgm.hpp"
#include "io/VehicleJson.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {

using nlohmann::json;

namespace {

constexpr int kFormatVersion = 1;
constexpr long long kMaxGridCells = 100LL * 1000 * 1000;

[[noreturn]] void fail(const std::string& ptr, const std::string& why) {
  throw ValidationError(ptr, why);
}

std::string fmt(double v) {
  std::ostringstream ss;
  ss.precision(6);
  ss << v;
  return ss.str();
}

/// Object view that tracks its pointer and which keys were read, so unknown keys are reported.
class Obj {
 public:
  Obj(const json& j, std::string ptr) : j_(j), ptr_(std::move(ptr)) {
    if (!j.is_object()) fail(ptr_, std::string("must be an object, got ") + j.type_name());
  }

  const std::string& ptr() const { return ptr_; }
  /// Pointer of a member, escaped per RFC 6901 (~ -> ~0, / -> ~1).
  std::string at(const std::string& key) const {
    std::string e;
    for (const char c : key)
      e += c == '~' ? std::string("~0") : c == '/' ? "~1" : std::string(1, c);
    return ptr_ + "/" + e;
  }
  bool has(const std::string& key) const { return j_.contains(key); }

  const json& get(const std::string& key) {
    known_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) fail(at(key), "missing required field");
    return *it;
  }
  const json* find(const std::string& key) {
    known_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }

  double number(const std::string& key) { return as_number(get(key), at(key)); }
  double number_or(const std::string& key, double def) {
    const json* v = find(key);
    return v ? as_number(*v, at(key)) : def;
  }
  double positive(const std::string& key) {
    const double v = number(key);
    if (!(v > 0.0)) fail(at(key), "must be > 0, got " + fmt(v));
    return v;
  }
  double positive_or(const std::string& key, double def) {
    const double v = number_or(key, def);
    if (!(v > 0.0)) fail(at(key), "must be > 0, got " + fmt(v));
    return v;
  }
  double non_negative_or(const std::string& key, double def) {
    const double v = number_or(key, def);
    if (v < 0.0) fail(at(key), "must be >= 0, got " + fmt(v));
    return v;
  }
  long long integer(const std::string& key) { return as_integer(get(key), at(key)); }
  std::string string(const std::string& key) { return as_string(get(key), at(key)); }

  /// Call after reading every field.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!known_.count(it.key())) fail(at(it.key()), "unknown field");
    }
  }

  static double as_number(const json& v, const std::string& ptr) {
    if (!v.is_number()) fail(ptr, std::string("must be a number, got ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(ptr, "must be a finite number");
    return d;
  }
  static long long as_integer(const json& v, const std::string& ptr) {
    if (!v.is_number_integer()) {
      fail(ptr, std::string("must be an integer, got ") +
                    (v.is_number() ? std::string("a fractional number") : v.type_name()));
    }
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(1LL << 62)) {
      fail(ptr, "integer out of range");
    }
    return v.get<long long>();
  }
  static std::string as_string(const json& v, const std::string& ptr) {
    if (!v.is_string()) fail(ptr, std::string("must be a string, got ") + v.type_name());
    return v.get<std::string>();
  }

 private:
  const json& j_;
  std::string ptr_;
  std::set<std::string> known_;
};

const json& array_at(const json& v, const std::string& ptr) {
  if (!v.is_array()) fail(ptr, std::string("must be an array, got ") + v.type_name());
  return v;
}

Pose2 read_pose(const json& v, const std::string& ptr) {
  Obj o(v, ptr);
  Pose2 p{o.number("x"), o.number("y"), o.number("yaw")};
  o.finish();
  return p;
}

Point2 read_point(const json& v, const std::string& ptr) {
  Obj o(v, ptr);
  Point2 p{o.number("x"), o.number("y")};
  o.finish();
  return p;
}

ObstacleType read_type(const json& v, const std::string& ptr) {
  const std::string s = Obj::as_string(v, ptr);
  for (ObstacleType t : {ObstacleType::Pedestrian, ObstacleType::Bicycle, ObstacleType::Car,
                         ObstacleType::Truck, ObstacleType::Generic}) {
    if (s == obstacle_type_name(t)) return t;
  }
  fail(ptr, "unknown obstacle type '" + s + "' (pedestrian, bicycle, car, truck, generic)");
}

bool read_bool(const json& v, const std::string& ptr) {
  if (!v.is_boolean()) fail(ptr, std::string("must be a boolean, got ") + v.type_name());
  return v.get<bool>();
}

Shape read_shape(Obj& o) {
  const bool has_box = o.has("box"), has_poly = o.has("polygon");
  if (has_box == has_poly) {
    fail(o.ptr(), has_box ? "give either 'box' or 'polygon', not both"
                          : "missing shape: give 'box' or 'polygon'");
  }
  if (has_box) {
    Obj b(o.get("box"), o.at("box"));
    OrientedBox box;
    box.center = {b.number("x"), b.number("y"), b.number("yaw")};
    box.length = b.positive("length");
    box.width = b.positive("width");
    b.finish();
    return box;
  }
  const std::string pp = o.at("polygon");
  const json& arr = array_at(o.get("polygon"), pp);
  Polygon poly;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    poly.vertices.push_back(read_point(arr[i], pp + "/" + std::to_string(i)));
  }
  return poly;
}

OccupancyGrid read_inline_grid(Obj& o) {
  OccupancyGrid g;
  const Point2 origin = read_point(o.get("origin"), o.at("origin"));
  g.origin_x = origin.x;
  g.origin_y = origin.y;
  g.resolution = o.positive("resolution");
  const long long w = o.integer("width"), h = o.integer("height");
  if (w <= 0) fail(o.at("width"), "must be > 0 (zero-size grid), got " + std::to_string(w));
  if (h <= 0) fail(o.at("height"), "must be > 0 (zero-size grid), got " + std::to_string(h));
  if (w * h > kMaxGridCells) {
    fail(o.ptr(), "grid of " + std::to_string(w * h) + " cells exceeds the limit of " +
                      std::to_string(kMaxGridCells));
  }
  g.width = static_cast<int>(w);
  g.height = static_cast<int>(h);
  const std::size_t n = static_cast<std::size_t>(w * h);
  const bool has_cells = o.has("cells"), has_rle = o.has("cells_rle");
  if (has_cells == has_rle) {
    fail(o.ptr(), has_cells ? "give either 'cells' or 'cells_rle', not both"
                            : "missing cells: give 'cells' or 'cells_rle'");
  }
  if (has_cells) {
    const std::string cp = o.at("cells");
    const json& arr = array_at(o.get("cells"), cp);
    if (arr.size() != n) {
      fail(cp,
           "has " + std::to_string(arr.size()) + " cells, width * height = " + std::to_string(n));
    }
    g.cells.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const long long v = Obj::as_integer(arr[i], cp + "/" + std::to_string(i));
      if (v != 0 && v != 1) fail(cp + "/" + std::to_string(i), "must be 0 (free) or 1 (occupied)");
      g.cells[i] = static_cast<std::uint8_t>(v);
    }
  } else {
    const std::string cp = o.at("cells_rle");
    const json& arr = array_at(o.get("cells_rle"), cp);
    g.cells.reserve(n);
    std::uint8_t value = 0;
    for (std::size_t i = 0; i < arr.size(); ++i, value ^= 1) {
      const std::string ip = cp + "/" + std::to_string(i);
      const long long run = Obj::as_integer(arr[i], ip);
      if (run < 0) fail(ip, "run length must be >= 0");
      if (static_cast<std::size_t>(run) > n - g.cells.size()) {
        fail(cp, "runs sum to more than width * height = " + std::to_string(n));
      }
      g.cells.insert(g.cells.end(), static_cast<std::size_t>(run), value);
    }
    if (g.cells.size() != n) {
      fail(cp, "runs sum to " + std::to_string(g.cells.size()) +
                   ", width * height = " + std::to_string(n));
    }
  }
  return g;
}

/// ROS map_server convention: image rows run top to bottom, origin is the lower-left pixel.
OccupancyGrid read_map_image(Obj& o, const ScenarioReadOptions& opt) {
  const std::string ip = o.at("image");
  const std::string image = o.string("image");
  if (!opt.allow_image_files) fail(ip, "image references are not allowed here; inline the grid");
  if (image.empty()) fail(ip, "must not be empty");
  OccupancyGrid g;
  g.resolution = o.positive("resolution");
  const std::string op = o.at("origin");
  const json& org = array_at(o.get("origin"), op);
  if (org.size() != 3) fail(op, "must be [x, y, yaw]");
  g.origin_x = Obj::as_number(org[0], op + "/0");
  g.origin_y = Obj::as_number(org[1], op + "/1");
  if (Obj::as_number(org[2], op + "/2") != 0.0) {
    fail(op + "/2", "rotated maps are not supported: yaw must be 0");
  }
  const double occ = o.number_or("occupied_thresh", 0.65);
  const double free = o.number_or("free_thresh", 0.196);
  if (!(occ > 0.0 && occ < 1.0)) fail(o.at("occupied_thresh"), "must be in (0, 1)");
  if (!(free >= 0.0 && free <= occ)) fail(o.at("free_thresh"), "must be in [0, occupied_thresh]");
  long long negate = 0;
  if (const json* v = o.find("negate")) {
    if (v->is_boolean()) {
      negate = v->get<bool>() ? 1 : 0;
    } else {
      negate = Obj::as_integer(*v, o.at("negate"));
      if (negate != 0 && negate != 1) fail(o.at("negate"), "must be 0 or 1");
    }
  }
  std::filesystem::path file(image);
  if (file.is_relative()) file = opt.base_dir / file;
  PgmImage img;
  try {
    img = read_pgm(file);
  } catch (const ValidationError& e) {
    fail(ip, e.reason());
  }
  g.width = img.width;
  g.height = img.height;
  g.cells.assign(static_cast<std::size_t>(img.width) * img.height, 0);
  for (int r = 0; r < img.height; ++r) {
    for (int c = 0; c < img.width; ++c) {
      const double v = img.pixels[static_cast<std::size_t>(r) * img.width + c];
      const double p = negate ? v / img.max_value : (img.max_value - v) / img.max_value;
      // Unknown (between the thresholds) counts as occupied: never plan through unseen space.
      const bool occupied = !(p < free);
      g.cells[static_cast<std::size_t>(img.height - 1 - r) * img.width + c] = occupied ? 1 : 0;
    }
  }
  return g;
}

void read_safety(const json& v, const std::string& ptr, SafetyZones& z) {
  Obj o(v, ptr);
  z.pedestrian = o.non_negative_or("pedestrian", z.pedestrian);
  z.bicycle = o.non_negative_or("bicycle", z.bicycle);
  z.car = o.non_negative_or("car", z.car);
  z.truck = o.non_negative_or("truck", z.truck);
  z.generic = o.non_negative_or("generic", z.generic);
  z.unpredicted_extra = o.non_negative_or("unpredicted_extra", z.unpredicted_extra);
  o.finish();
}

Layout read_layout(const json& v, const std::string& ptr) {
  const std::string s = Obj::as_string(v, ptr);
  for (Layout l : {Layout::Docking, Layout::ConstructionSite, Layout::Maze, Layout::Custom}) {
    if (s == layout_name(l)) return l;
  }
  fail(ptr, "unknown layout '" + s + "' (docking, construction_site, maze, custom)");
}

std::string idx(const std::string& base, std::size_t i) {
  return base + "/" + std::to_string(i);
}

void check_polygon(const Shape& shape, const std::string& ptr) {
  const auto* poly = std::get_if<Polygon>(&shape);
  if (!poly) {
    const auto& b = std::get<OrientedBox>(shape);
    if (!(b.length > 0.0)) fail(ptr + "/box/length", "must be > 0");
    if (!(b.width > 0.0)) fail(ptr + "/box/width", "must be > 0");
    return;
  }
  const std::string pp = ptr + "/polygon";
  if (poly->vertices.size() < 3) fail(pp, "needs at least 3 vertices");
  if (polygon_self_intersects(poly->vertices)) fail(pp, "polygon self-intersects");
  if (signed_area2(poly->vertices) <= 0.0) {
    fail(pp, "vertices must be counter-clockwise (signed area <= 0)");
  }
}

/// Inside the bounds up to 1 um, so that a slot whose edge lies on the bound by construction
/// (corner = pose + rounded sin/cos terms) is not rejected for a rounding error.
bool inside(const Workspace& w, const Point2& p) {
  constexpr double eps = 1e-6;
  return p.x >= w.x_min - eps && p.x <= w.x_max + eps && p.y >= w.y_min - eps &&
         p.y <= w.y_max + eps;
}

bool finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

void check_finite(const Pose2& p, const std::string& ptr) {
  if (!finite(p)) fail(ptr, "must be finite");
}

}  // namespace

const char* obstacle_type_name(ObstacleType t) {
  switch (t) {
    case ObstacleType::Pedestrian:
      return "pedestrian";
    case ObstacleType::Bicycle:
      return "bicycle";
    case ObstacleType::Car:
      return "car";
    case ObstacleType::Truck:
      return "truck";
    case ObstacleType::Generic:
      return "generic";
  }
  return "generic";
}

const char* layout_name(Layout l) {
  switch (l) {
    case Layout::Docking:
      return "docking";
    case Layout::ConstructionSite:
      return "construction_site";
    case Layout::Maze:
      return "maze";
    case Layout::Custom:
      return "custom";
  }
  return "custom";
}

void validate_scenario(const Scenario& s) {
  const Workspace& w = s.workspace;
  for (double v : {w.x_min, w.y_min, w.x_max, w.y_max}) {
    if (!std::isfinite(v)) fail("/workspace", "bounds must be finite");
  }
  if (!(w.x_max > w.x_min)) fail("/workspace/x_max", "must be > x_min");
  if (!(w.y_max > w.y_min)) fail("/workspace/y_max", "must be > y_min");

  io::check_vehicle(s.vehicle);

  const SafetyZones& z = s.safety;
  for (const auto& [name, m] : {std::pair{"pedestrian", z.pedestrian},
                                {"bicycle", z.bicycle},
                                {"car", z.car},
                                {"truck", z.truck},
                                {"generic", z.generic},
                                {"unpredicted_extra", z.unpredicted_extra}}) {
    if (!(m >= 0.0) || !std::isfinite(m)) {
      fail(std::string("/safety_zones/") + name, "must be >= 0");
    }
  }

  if (s.grid) {
    const OccupancyGrid& g = *s.grid;
    if (!std::isfinite(g.origin_x) || !std::isfinite(g.origin_y)) {
      fail("/occupancy/origin", "must be finite");
    }
    if (!(g.resolution > 0.0) || !std::isfinite(g.resolution)) {
      fail("/occupancy/resolution", "must be > 0");
    }
    if (g.width <= 0) fail("/occupancy/width", "must be > 0 (zero-size grid)");
    if (g.height <= 0) fail("/occupancy/height", "must be > 0 (zero-size grid)");
    if (g.cells.size() != static_cast<std::size_t>(g.width) * g.height) {
      fail("/occupancy/cells_rle", "has " + std::to_string(g.cells.size()) +
                                       " cells, width * height = " +
                                       std::to_string(static_cast<long long>(g.width) * g.height));
    }
  }

  std::set<std::string> ids;
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const auto& o = s.obstacles[i];
    const std::string p = idx("/static_obstacles", i);
    if (o.id.empty()) fail(p + "/id", "must not be empty");
    if (!ids.insert(o.id).second) fail(p + "/id", "duplicate obstacle id '" + o.id + "'");
    check_polygon(o.shape, p);
  }
  for (std::size_t i = 0; i < s.dynamic_obstacles.size(); ++i) {
    const auto& o = s.dynamic_obstacles[i];
    const std::string p = idx("/dynamic_obstacles", i);
    if (o.id.empty()) fail(p + "/id", "must not be empty");
    if (!ids.insert(o.id).second) fail(p + "/id", "duplicate obstacle id '" + o.id + "'");
    check_polygon(o.shape, p);
    check_finite(o.pose, p + "/pose");
    for (std::size_t k = 0; k < o.prediction.size(); ++k) {
      const std::string kp = idx(p + "/prediction", k);
      if (!std::isfinite(o.prediction[k].t)) fail(kp + "/t", "must be finite");
      check_finite(o.prediction[k].pose, kp);
      if (k > 0 && !(o.prediction[k].t > o.prediction[k - 1].t)) {
        fail(kp + "/t", "prediction times must be strictly increasing (" + fmt(o.prediction[k].t) +
                            " after " + fmt(o.prediction[k - 1].t) + ")");
      }
    }
  }

  if (s.slots.empty()) fail("/slots", "needs at least one slot");
  std::set<std::string> slot_ids;
  for (std::size_t i = 0; i < s.slots.size(); ++i) {
    const auto& sl = s.slots[i];
    const std::string p = idx("/slots", i);
    if (sl.id.empty()) fail(p + "/id", "must not be empty");
    if (!slot_ids.insert(sl.id).second) fail(p + "/id", "duplicate slot id '" + sl.id + "'");
  }
  for (std::size_t i = 0; i < s.slots.size(); ++i) {
    const auto& sl = s.slots[i];
    const std::string p = idx("/slots", i);
    check_finite(sl.pose, p + "/pose");
    if (!(sl.width > 0.0) || !std::isfinite(sl.width)) fail(p + "/width", "must be > 0");
    if (!(sl.depth > 0.0) || !std::isfinite(sl.depth)) fail(p + "/depth", "must be > 0");
    if (!(sl.back_offset >= 0.0 && sl.back_offset <= sl.depth)) {
      fail(p + "/back_offset", "must be in [0, depth]");
    }
    for (const Point2& c : slot_corners(sl)) {
      if (!inside(w, c)) {
        fail(p, "slot '" + sl.id + "' lies outside the workspace (corner at " + fmt(c.x) + ", " +
                    fmt(c.y) + ")");
      }
    }
    std::set<std::string> seen;
    for (std::size_t k = 0; k < sl.neighbours.size(); ++k) {
      const std::string& n = sl.neighbours[k];
      const std::string kp = idx(p + "/neighbours", k);
      if (n == sl.id) fail(kp, "a slot cannot be its own neighbour");
      if (!slot_ids.count(n)) fail(kp, "unknown slot id '" + n + "'");
      if (!seen.insert(n).second) fail(kp, "duplicate neighbour '" + n + "'");
    }
  }
  if (!slot_ids.count(s.target_slot)) {
    fail("/target_slot", "unknown slot id '" + s.target_slot + "'");
  }

  const TrailerAxleState& P = s.initial;
  for (double x : {P.beta, P.delta, P.x, P.y}) {
    if (!std::isfinite(x)) fail("/initial", "must be finite");
  }
  if (!inside(w, {P.x, P.y})) fail("/initial", "trailer axle lies outside the workspace");
  const double gamma = hitch_angle(P.beta, P.delta);
  if (std::abs(gamma) > s.vehicle.gamma_max) {
    fail("/initial/beta", "hitch angle beta - delta = " + fmt(gamma) +
                              " rad exceeds the vehicle's gamma_max " + fmt(s.vehicle.gamma_max));
  }
}

Scenario scenario_from_json(const json& doc, const ScenarioReadOptions& opt) {
  Scenario s;
  Obj root(doc, "");
  {
    const long long ver = root.integer("format_version");
    if (ver != kFormatVersion) {
      fail("/format_version", "unsupported version " + std::to_string(ver) +
                                  " (this reader: " + std::to_string(kFormatVersion) + ")");
    }
  }
  s.name = root.string("name");
  if (const json* l = root.find("layout")) s.layout = read_layout(*l, "/layout");
  {
    Obj w(root.get("workspace"), "/workspace");
    s.workspace = {w.number("x_min"), w.number("y_min"), w.number("x_max"), w.number("y_max")};
    w.finish();
  }
  if (const json* v = root.find("vehicle"))
    s.vehicle = io::vehicle_from_json(*v, "/vehicle", io::MissingFields::UseDefaults, s.vehicle);
  if (const json* z = root.find("safety_zones")) read_safety(*z, "/safety_zones", s.safety);
  if (const json* g = root.find("occupancy")) {
    Obj o(*g, "/occupancy");
    s.grid = o.has("image") ? read_map_image(o, opt) : read_inline_grid(o);
    o.finish();
  }
  if (const json* arr = root.find("static_obstacles")) {
    array_at(*arr, "/static_obstacles");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      Obj o((*arr)[i], idx("/static_obstacles", i));
      StaticObstacle so;
      so.id = o.string("id");
      so.type = read_type(o.get("type"), o.at("type"));
      so.shape = read_shape(o);
      o.finish();
      s.obstacles.push_back(std::move(so));
    }
  }
  if (const json* arr = root.find("dynamic_obstacles")) {
    array_at(*arr, "/dynamic_obstacles");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      Obj o((*arr)[i], idx("/dynamic_obstacles", i));
      DynamicObstacle d;
      d.id = o.string("id");
      d.type = read_type(o.get("type"), o.at("type"));
      d.shape = read_shape(o);
      d.pose = read_pose(o.get("pose"), o.at("pose"));
      if (const json* pr = o.find("prediction")) {
        const std::string pp = o.at("prediction");
        array_at(*pr, pp);
        for (std::size_t k = 0; k < pr->size(); ++k) {
          Obj t((*pr)[k], idx(pp, k));
          TimedPose tp;
          tp.t = t.number("t");
          tp.pose = {t.number("x"), t.number("y"), t.number("yaw")};
          t.finish();
          d.prediction.push_back(tp);
        }
      }
      o.finish();
      s.dynamic_obstacles.push_back(std::move(d));
    }
  }
  {
    const json& arr = array_at(root.get("slots"), "/slots");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      Obj o(arr[i], idx("/slots", i));
      ParkingSlot sl;
      sl.id = o.string("id");
      sl.pose = read_pose(o.get("pose"), o.at("pose"));
      sl.width = o.positive("width");
      sl.depth = o.positive("depth");
      sl.back_offset = o.non_negative_or("back_offset", sl.back_offset);
      if (const json* n = o.find("neighbours")) {
        array_at(*n, o.at("neighbours"));
        for (std::size_t k = 0; k < n->size(); ++k) {
          sl.neighbours.push_back(Obj::as_string((*n)[k], idx(o.at("neighbours"), k)));
        }
      }
      o.finish();
      s.slots.push_back(std::move(sl));
    }
  }
  s.target_slot = root.string("target_slot");
  if (const json* e = root.find("expected")) {
    Obj o(*e, "/expected");
    ScenarioExpectation x;
    x.feasible = read_bool(o.get("feasible"), o.at("feasible"));
    x.why = o.string("why");
    if (o.has("kind")) x.kind = o.string("kind");
    if (const json* c = o.find("certified")) x.certified = read_bool(*c, o.at("certified"));
    o.finish();
    s.expected = std::move(x);
  }
  {
    Obj p(root.get("initial"), "/initial");
    s.initial = {p.number("beta"), p.number("delta"), p.number("x"), p.number("y")};
    p.finish();
  }
  root.finish();
  validate_scenario(s);
  return s;
}

namespace {

json pose_json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}

void shape_json(const Shape& shape, json& o) {
  if (const auto* b = std::get_if<OrientedBox>(&shape)) {
    o["box"] = {{"x", b->center.x},
                {"y", b->center.y},
                {"yaw", b->center.yaw},
                {"length", b->length},
                {"width", b->width}};
  } else {
    json arr = json::array();
    for (const auto& v : std::get<Polygon>(shape).vertices) arr.push_back({{"x", v.x}, {"y", v.y}});
    o["polygon"] = std::move(arr);
  }
}

void write_stable(const json& j, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  const std::string close(static_cast<std::size_t>(indent), ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {  // nlohmann::json keeps keys sorted
      if (!first) out += ",\n";
      first = false;
      out += pad + json(it.key()).dump() + ": ";
      write_stable(it.value(), indent + 2, out);
    }
    out += "\n" + close + "}";
  } else if (j.is_array()) {
    bool scalars = true;
    for (const auto& e : j) scalars = scalars && !e.is_structured();
    if (j.empty() || scalars) {
      out += j.dump();  // compact, one line
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) out += ",\n";
      out += pad;
      write_stable(j[i], indent + 2, out);
    }
    out += "\n" + close + "]";
  } else {
    out += j.dump();
  }
}

}  // namespace

json scenario_to_json(const Scenario& s) {
  json j;
  j["format_version"] = kFormatVersion;
  j["name"] = s.name;
  j["layout"] = layout_name(s.layout);
  j["workspace"] = {{"x_min", s.workspace.x_min},
                    {"y_min", s.workspace.y_min},
                    {"x_max", s.workspace.x_max},
                    {"y_max", s.workspace.y_max}};
  j["vehicle"] = io::vehicle_to_json(s.vehicle);
  const SafetyZones& z = s.safety;
  j["safety_zones"] = {{"pedestrian", z.pedestrian},
                       {"bicycle", z.bicycle},
                       {"car", z.car},
                       {"truck", z.truck},
                       {"generic", z.generic},
                       {"unpredicted_extra", z.unpredicted_extra}};
  if (s.grid) {
    const OccupancyGrid& g = *s.grid;
    json rle = json::array();
    std::uint8_t value = 0;
    std::size_t run = 0;
    for (const std::uint8_t c : g.cells) {
      const std::uint8_t b = c ? 1 : 0;
      if (b != value) {
        rle.push_back(run);
        run = 0;
        value = b;
      }
      ++run;
    }
    rle.push_back(run);
    j["occupancy"] = {{"origin", {{"x", g.origin_x}, {"y", g.origin_y}}},
                      {"resolution", g.resolution},
                      {"width", g.width},
                      {"height", g.height},
                      {"cells_rle", std::move(rle)}};
  }
  json so = json::array();
  for (const auto& o : s.obstacles) {
    json e = {{"id", o.id}, {"type", obstacle_type_name(o.type)}};
    shape_json(o.shape, e);
    so.push_back(std::move(e));
  }
  j["static_obstacles"] = std::move(so);
  json dyn = json::array();
  for (const auto& o : s.dynamic_obstacles) {
    json e = {{"id", o.id}, {"type", obstacle_type_name(o.type)}, {"pose", pose_json(o.pose)}};
    shape_json(o.shape, e);
    json pr = json::array();
    for (const auto& tp : o.prediction) {
      pr.push_back({{"t", tp.t}, {"x", tp.pose.x}, {"y", tp.pose.y}, {"yaw", tp.pose.yaw}});
    }
    e["prediction"] = std::move(pr);
    dyn.push_back(std::move(e));
  }
  j["dynamic_obstacles"] = std::move(dyn);
  json slots = json::array();
  for (const auto& sl : s.slots) {
    slots.push_back({{"id", sl.id},
                     {"pose", pose_json(sl.pose)},
                     {"width", sl.width},
                     {"depth", sl.depth},
                     {"back_offset", sl.back_offset},
                     {"neighbours", sl.neighbours}});
  }
  j["slots"] = std::move(slots);
  j["target_slot"] = s.target_slot;
  // Written only when present, so that scenes without it keep their bytes.
  if (s.expected) {
    json e = {{"feasible", s.expected->feasible}, {"why", s.expected->why}};
    if (!s.expected->kind.empty()) e["kind"] = s.expected->kind;
    if (s.expected->certified) e["certified"] = *s.expected->certified;
    j["expected"] = std::move(e);
  }
  j["initial"] = {
      {"beta", s.initial.beta}, {"delta", s.initial.delta}, {"x", s.initial.x}, {"y", s.initial.y}};
  return j;
}

std::string json_to_stable_string(const json& j) {
  std::string out;
  write_stable(j, 0, out);
  out += "\n";
  return out;
}

std::string scenario_to_string(const Scenario& s) {
  return json_to_stable_string(scenario_to_json(s));
}

Scenario load_scenario_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ValidationError("", "cannot open scenario file '" + file.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  json doc;
  try {
    doc = json::parse(ss.str());
  } catch (const json::exception& e) {
    throw ValidationError("", "'" + file.string() + "' is not valid JSON: " + e.what());
  }
  ScenarioReadOptions opt;
  opt.base_dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  return scenario_from_json(doc, opt);
}

void save_scenario_file(const Scenario& s, const std::filesystem::path& file) {
  const std::string text = scenario_to_string(s);
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp.string() + "'");
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write '" + tmp.string() + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write '" + file.string() + "'");
  }
}

}  // namespace dockpilot
