// dockpilot bench park: plan, post-process and drive every case on the plant, and count the
// trucks that end in the slot within 5.1 without touching anything (issue 13, item 4). The plans
// and the driven footprints are checked here, independently of what the pipeline reports about
// itself, with the exact geometric reference. Timing figures are wall-clock on whatever machine
// runs it (core reads no clock; the clock is read here).
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "PlanningPipeline.hpp"
#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/execution/PlanExecutor.hpp"
#include "io/AtomicFile.hpp"
#include "io/DataDir.hpp"
#include "io/ScenarioJson.hpp"

namespace dockpilot::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;

// Drivability tolerances of issue 13, item 1.
constexpr double kStartPosTol = 0.01;           // [m] trailer axle vs the vehicle's pose
constexpr double kStartYawTol = 0.1 * kDeg;     // [rad] truck and trailer yaw at the start
constexpr double kJunctionPosTol = 0.01;        // [m] truck and trailer axle at a junction
constexpr double kJunctionYawTol = 0.2 * kDeg;  // [rad] truck and trailer yaw at a junction
// Parking in the slot, on top of 5.1 (which measures to the path, not to the slot).
constexpr double kSlotLateralTol = 0.10;        // [m]
constexpr double kSlotHeadingTol = 3.0 * kDeg;  // [rad]

const char* const kDefectKinds[] = {"start_offset", "junction_gap", "limit", "plan_collision"};
const char* const kErrorFigures[] = {"ef_lat_m",         "ef_beta_deg",        "ef_delta_deg",
                                     "mo_lat_m",         "mae_lat_m",          "slot_lateral_m",
                                     "slot_heading_deg", "slot_longitudinal_m", "reverse_m",
                                     "direction_changes"};

void park_usage() {
  std::fprintf(
      stderr,
      "usage: dockpilot bench park [--planners LIST] [--scenes DIR] [--cases A,B,...]\n"
      "         [--runs N] [--seed S] [--budget-ms MS] [--search-threads 1|2]\n"
      "         [--plant lagged|kinematic]\n"
      "         [--shard K/N] [--json PATH] [--markdown PATH]\n"
      "       dockpilot bench park --merge A.json B.json ... --json OUT.json [--markdown PATH]\n"
      "  For every planner (LIST of cascade, iam, clrrt; default cascade), case (the JSON\n"
      "  files of DIR, default tests/data/scenarios/standard; --cases picks file stems) and\n"
      "  seed (S..S+N-1, default 1..3): plans within MS (default 2000) wall-clock ms,\n"
      "  post-processes from the scenario's start, checks the plan with the exact collision\n"
      "  reference, drives it on the plant (default lagged) and checks the driven footprints.\n"
      "  Parked = 5.1 met, no driven contact, trailer axle within 0.10 m and 3 deg of the\n"
      "  slot pose. --shard K/N runs the cases with index %% N == K (sorted by name);\n"
      "  --merge joins shard outputs (same config) and recomputes the summary.\n"
      "  --search-threads 2 runs the search's next attempt beside the current one (less wall\n"
      "  time on idle cores, more CPU time; default 1).\n");
}

struct BenchConfig {
  std::vector<std::string> planners = {"cascade"};
  std::string scenes = "tests/data/scenarios/standard";
  std::vector<std::string> cases;  // file stems; empty = all
  int runs = 3;
  std::uint64_t seed = 1;
  double budget_ms = 2000.0;
  int search_threads = 1;
  std::string plant = "lagged";
};

struct Shard {
  int index = 0;
  int count = 1;
};

Shard parse_shard(const std::string& v) {
  const std::size_t slash = v.find('/');
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 6 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (slash == std::string::npos || !digits(v.substr(0, slash)) || !digits(v.substr(slash + 1)))
    throw std::invalid_argument("--shard: expected K/N with integers 0 <= K < N, got '" + v + "'");
  Shard s{std::stoi(v.substr(0, slash)), std::stoi(v.substr(slash + 1))};
  if (s.count < 1 || s.index >= s.count)
    throw std::invalid_argument("--shard: expected K/N with 0 <= K < N, got '" + v + "'");
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

json dist(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  return {{"n", v.size()},
          {"mean", mean},
          {"p50", quantile(v, 0.5)},
          {"p95", quantile(v, 0.95)},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

// JSON has no NaN: a figure the executor could not compute is null.
json num(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

double dist2(double ax, double ay, double bx, double by) {
  return std::hypot(ax - bx, ay - by);
}

// --- The independent drivability check (issue 13, item 1) ---

struct PlanCheck {
  std::map<std::string, int> defects;  // kind -> occurrences
  std::string first_defect, detail;
  double start_pos_m = 0.0, start_beta_deg = 0.0, start_delta_deg = 0.0;
  double max_junction_pos_m = 0.0, max_junction_yaw_deg = 0.0;
  double max_steering_rad = 0.0, max_hitch_rad = 0.0;
  int samples = 0;

  void add(const char* kind, const std::string& why) {
    if (defects[kind]++ == 0 && first_defect.empty()) {
      first_defect = kind;
      detail = why;
    }
  }
  bool ok() const { return first_defect.empty(); }
};

PlanCheck check_plan(const Plan& plan, const TrailerAxleState& start, const VehicleParams& v,
                     const ExactCollisionReference& exact) {
  PlanCheck c;
  for (const char* k : kDefectKinds) c.defects[k] = 0;
  if (plan.maneuvers.empty() || plan.maneuvers.front().samples.empty()) {
    c.add("start_offset", "the plan has no samples");
    return c;
  }
  const PlanSample& s0 = plan.maneuvers.front().samples.front();
  c.start_pos_m = dist2(s0.x_trailer, s0.y_trailer, start.x, start.y);
  c.start_beta_deg = std::abs(wrap_angle(s0.beta - start.beta)) / kDeg;
  c.start_delta_deg = std::abs(wrap_angle(s0.delta - start.delta)) / kDeg;
  if (c.start_pos_m > kStartPosTol || c.start_beta_deg * kDeg > kStartYawTol ||
      c.start_delta_deg * kDeg > kStartYawTol)
    c.add("start_offset", fmt("first sample %.3f m, beta %.2f deg, delta %.2f deg off the start",
                              c.start_pos_m, c.start_beta_deg, c.start_delta_deg));
  for (std::size_t k = 0; k + 1 < plan.maneuvers.size(); ++k) {
    if (plan.maneuvers[k].samples.empty() || plan.maneuvers[k + 1].samples.empty()) {
      c.add("junction_gap", "maneuver " + std::to_string(k) + " or the next has no samples");
      continue;
    }
    const PlanSample& a = plan.maneuvers[k].samples.back();
    const PlanSample& b = plan.maneuvers[k + 1].samples.front();
    const double pos = std::max(dist2(a.x_truck, a.y_truck, b.x_truck, b.y_truck),
                                dist2(a.x_trailer, a.y_trailer, b.x_trailer, b.y_trailer));
    const double yaw =
        std::max(std::abs(wrap_angle(a.beta - b.beta)), std::abs(wrap_angle(a.delta - b.delta)));
    c.max_junction_pos_m = std::max(c.max_junction_pos_m, pos);
    c.max_junction_yaw_deg = std::max(c.max_junction_yaw_deg, yaw / kDeg);
    if (pos > kJunctionPosTol || yaw > kJunctionYawTol)
      c.add("junction_gap", "junction " + std::to_string(k) + "/" + std::to_string(k + 1) +
                                fmt(": %.3f m, %.2f deg", pos, yaw / kDeg));
  }
  for (std::size_t k = 0; k < plan.maneuvers.size(); ++k)
    for (std::size_t i = 0; i < plan.maneuvers[k].samples.size(); ++i) {
      const PlanSample& s = plan.maneuvers[k].samples[i];
      ++c.samples;
      const double gamma = std::abs(hitch_angle(s.beta, s.delta));
      c.max_steering_rad = std::max(c.max_steering_rad, std::abs(s.steering));
      c.max_hitch_rad = std::max(c.max_hitch_rad, gamma);
      // 1e-9: the planners clamp to the bound itself; rounding must not count as a defect.
      if (std::abs(s.steering) > v.alpha_max + 1e-9 || gamma > v.gamma_max + 1e-9)
        c.add("limit", "maneuver " + std::to_string(k) + " sample " + std::to_string(i) +
                           fmt(": steering %.3f rad, hitch %.3f rad", s.steering, gamma));
      if (exact.exact_collides(s.truck_state()))
        c.add("plan_collision", "maneuver " + std::to_string(k) + " sample " + std::to_string(i) +
                                    fmt(" at truck axle (%.2f, %.2f)", s.x_truck, s.y_truck));
    }
  return c;
}

// --- Driven footprint check ---

struct Contact {
  std::string kind;    // workspace, grid, static
  std::string body;    // truck, trailer
  double depth = 0.0;  // [m]
};

// How far a rectangle (corners in order) reaches into the scene: beyond the workspace edge (the
// farthest corner outside), into the safety zone of a static obstacle (margin minus the exact
// distance, so an overlap reads as the full margin), or into occupied cells (the deepest cell
// centre inside the rectangle, 0 for a cell that only touches it). Only called on samples the
// exact reference flags, so it may be slow.
void deepest_contact(const std::array<Point2, 4>& r, const char* body, const Scenario& sc,
                     Contact& best) {
  auto take = [&](const char* kind, double d) {
    if (best.kind.empty() || d > best.depth) best = {kind, body, d};
  };
  const Workspace& w = sc.workspace;
  double out = -1.0;
  for (const Point2& p : r)
    out = std::max({out, w.x_min - p.x, p.x - w.x_max, w.y_min - p.y, p.y - w.y_max});
  if (out >= 0.0) take("workspace", out);
  const std::vector<Point2> rect(r.begin(), r.end());
  for (const StaticObstacle& o : sc.obstacles) {
    std::vector<Point2> poly;
    if (const auto* b = std::get_if<OrientedBox>(&o.shape)) {
      const double c = std::cos(b->center.yaw), s = std::sin(b->center.yaw);
      for (const auto& [lx, ly] : {std::pair{0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}, {0.5, -0.5}})
        poly.push_back({b->center.x + c * lx * b->length - s * ly * b->width,
                        b->center.y + s * lx * b->length + c * ly * b->width});
    } else {
      poly = std::get<Polygon>(o.shape).vertices;
    }
    const double m = sc.safety.margin(o.type);
    const double d = ExactCollisionReference::polygon_distance(rect, poly);
    if (d <= m) take("static", m - d);
  }
  if (sc.grid) {
    const OccupancyGrid& g = *sc.grid;
    double x0 = r[0].x, x1 = r[0].x, y0 = r[0].y, y1 = r[0].y;
    for (const Point2& p : r)
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    const int c0 = std::max(0, static_cast<int>(std::floor((x0 - g.origin_x) / g.resolution)));
    const int c1 = std::min(g.width - 1, static_cast<int>((x1 - g.origin_x) / g.resolution));
    const int r0 = std::max(0, static_cast<int>(std::floor((y0 - g.origin_y) / g.resolution)));
    const int r1 = std::min(g.height - 1, static_cast<int>((y1 - g.origin_y) / g.resolution));
    double deepest = -1.0;
    for (int row = r0; row <= r1; ++row)
      for (int col = c0; col <= c1; ++col) {
        if (!g.occupied(col, row)) continue;
        const Point2 p{g.origin_x + (col + 0.5) * g.resolution,
                       g.origin_y + (row + 0.5) * g.resolution};
        // Signed distance to the nearest edge, > 0 inside: the reference lists the corners
        // counter-clockwise (right rear, right front, left front, left rear).
        double inside = 1e9;
        for (int e = 0; e < 4; ++e) {
          const Point2& a = r[e];
          const Point2& b = r[(e + 1) % 4];
          const double len = std::hypot(b.x - a.x, b.y - a.y);
          inside = std::min(inside, ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) / len);
        }
        deepest = std::max(deepest, inside);
      }
    // A cell can touch the rectangle with its centre up to half a diagonal outside it.
    if (deepest >= -std::numbers::sqrt2 * 0.5 * g.resolution - 1e-9)
      take("grid", std::max(0.0, deepest));
  }
}

json contact_json(std::size_t index, const DrivenSample& d, const Contact& c) {
  return {{"index", index},
          {"t_s", d.sample.t},
          {"maneuver", d.maneuver},
          {"x_truck", d.sample.x_truck},
          {"y_truck", d.sample.y_truck},
          {"kind", c.kind},
          {"body", c.body},
          {"depth_m", c.depth}};
}

json check_driven(const ExecutionResult& r, const Scenario& sc,
                  const ExactCollisionReference& exact) {
  int hits = 0;
  json first = nullptr, deepest = nullptr;
  double deepest_depth = -1.0;
  for (std::size_t i = 0; i < r.driven.size(); ++i) {
    const TruckAxleState s = r.driven[i].sample.truck_state();
    if (!exact.exact_collides(s)) continue;
    ++hits;
    Contact c;
    deepest_contact(exact.truck_corners(s), "truck", sc, c);
    deepest_contact(exact.trailer_corners(s), "trailer", sc, c);
    if (c.kind.empty()) {
      // Closed sets meeting at a boundary only: the reference still names the kind.
      c.kind = exact.outside_workspace(s) ? "workspace"
               : exact.grid_collides(s)   ? "grid"
                                          : "static";
      c.body = "unknown";
    }
    if (first.is_null()) first = contact_json(i, r.driven[i], c);
    if (c.depth > deepest_depth) {
      deepest_depth = c.depth;
      deepest = contact_json(i, r.driven[i], c);
    }
  }
  return {{"samples_checked", r.driven.size()},
          {"contact_samples", hits},
          {"first", first},
          {"deepest", deepest}};
}

// --- One attempt ---

const ParkingSlot* find_slot(const Scenario& sc) {
  for (const ParkingSlot& s : sc.slots)
    if (s.id == sc.target_slot) return &s;
  return nullptr;
}

// CPU time of the process [ms]: the planning work of every thread (the search's second thread
// included, also the attempts it cancels), unaffected by other processes sharing the cores. The
// bench runs one case at a time, so nothing else of the process runs while it plans.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

json run_attempt(const BenchConfig& cfg, const std::string& planner, const std::string& case_name,
                 const Scenario& sc, const TwoLevelCollisionChecker& chk,
                 const ExactCollisionReference& exact, std::uint64_t seed) {
  using clock = std::chrono::steady_clock;
  PlanOptions o;
  o.planner = planner;
  o.seed = seed;
  o.budget_ms = cfg.budget_ms;
  o.search_threads = cfg.search_threads;
  json row = {{"planner", planner}, {"case", case_name}, {"seed", seed}};
  const auto t0 = clock::now();
  const double cpu0 = thread_cpu_ms();
  // The product's chain: a plan is a result only when it is drivable (DrivablePlanSearch over
  // planners and seeds, each plan post-processed from the truck's pose).
  const DrivableTimedPlan dp = plan_drivable(o, sc, chk, sc.initial);
  const auto t2 = clock::now();
  const double cpu = thread_cpu_ms() - cpu0;
  PostProcessed pp = dp.result.processed;
  const bool planned = dp.result.solved_attempts > 0;
  pp.plan.vehicle = sc.vehicle;
  const double e2e = std::chrono::duration<double, std::milli>(t2 - t0).count();
  row["plan_status"] = to_string(pp.plan.status);
  row["planned"] = planned;
  row["plan_ms"] = dp.ms;
  row["post_ms"] = 0.0;  // inside plan_ms: every attempt is post-processed by the search
  row["e2e_ms"] = e2e;
  row["e2e_cpu_ms"] = cpu;
  row["attempts"] = dp.result.attempts;
  row["not_drivable_because"] = pp.drivable ? json(nullptr) : json(pp.why);
  row["connection"] = planned ? json(to_string(pp.connection)) : json(nullptr);
  row["drivable_claimed"] = planned && pp.drivable;
  std::string reason, detail;
  auto fail = [&](std::string r, std::string d) {
    if (!reason.empty()) return;
    reason = std::move(r);
    detail = std::move(d);
  };
  if (!planned) fail("no_plan:" + std::string(to_string(pp.plan.status)), pp.why);
  bool drivable = false;
  if (planned) {
    const PlanCheck c = check_plan(pp.plan, sc.initial, sc.vehicle, exact);
    json defects = json::object();
    for (const char* k : kDefectKinds) defects[k] = c.defects.at(k);
    row["maneuvers"] = pp.plan.maneuvers.size();
    double reverse = 0.0;
    for (const Maneuver& m : pp.plan.maneuvers)
      if (m.direction == Direction::Reverse) reverse += m.length();
    row["reverse_m"] = reverse;
    row["check"] = {{"defects", defects},
                    {"first_defect", c.ok() ? json(nullptr) : json(c.first_defect)},
                    {"detail", c.ok() ? json(nullptr) : json(c.detail)},
                    {"plan_samples", c.samples},
                    {"start_pos_m", c.start_pos_m},
                    {"start_beta_deg", c.start_beta_deg},
                    {"start_delta_deg", c.start_delta_deg},
                    {"max_junction_pos_m", c.max_junction_pos_m},
                    {"max_junction_yaw_deg", c.max_junction_yaw_deg},
                    {"max_steering_rad", c.max_steering_rad},
                    {"max_hitch_rad", c.max_hitch_rad}};
    if (!pp.drivable)
      fail("not_drivable:" + std::string(to_string(pp.connection)), pp.why);
    else if (!c.ok())
      fail("not_drivable:" + c.first_defect, c.detail);
    drivable = pp.drivable && c.ok();
  } else {
    row["maneuvers"] = 0;
    row["reverse_m"] = nullptr;
    row["check"] = nullptr;
  }
  row["drivable"] = drivable;
  // Until the planner reports when its first drivable plan appeared, that is the whole call.
  row["first_drivable_ms"] = drivable ? json(e2e) : json(nullptr);
  bool parked = false;
  // Driven whenever the pipeline would drive it (a run in the product starts on pp.drivable),
  // so a plan the check rejects still shows what the truck does with it.
  if (planned && pp.drivable) {
    ExecutionParams ep;
    if (cfg.plant == "kinematic") ep.plant = PlantOptions{};
    const ExecutionResult r = PlanExecutor(sc.vehicle, ep).run(pp.plan, sc.initial, &chk);
    const ExecutionMetrics& m = r.metrics;
    row["execution"] = {{"status", to_string(r.status)},     {"ef_lat_m", num(m.ef_lat_m)},
                        {"ef_beta_deg", num(m.ef_beta_deg)}, {"ef_delta_deg", num(m.ef_delta_deg)},
                        {"mo_lat_m", num(m.mo_lat_m)},       {"mae_lat_m", num(m.mae_lat_m)},
                        {"duration_s", num(m.duration_s)},   {"success", m.success}};
    const json driven = check_driven(r, sc, exact);
    row["driven_collision"] = driven;
    const ParkingSlot* slot = find_slot(sc);
    json slot_j = nullptr;
    bool in_slot = false;
    std::string slot_miss;
    if (slot && !r.driven.empty()) {
      const TrailerAxleState f = r.driven.back().sample.trailer_state();
      const double c = std::cos(slot->pose.yaw), s = std::sin(slot->pose.yaw);
      const double dx = f.x - slot->pose.x, dy = f.y - slot->pose.y;
      const double lon = dx * c + dy * s, lat = -dx * s + dy * c;
      const double heading = std::abs(wrap_angle(f.delta - slot->pose.yaw));
      slot_j = {
          {"lateral_m", std::abs(lat)}, {"heading_deg", heading / kDeg}, {"longitudinal_m", lon}};
      if (std::abs(lat) > kSlotLateralTol)
        slot_miss = fmt("lateral %.3f m > %.2f m", std::abs(lat), kSlotLateralTol);
      else if (heading > kSlotHeadingTol)
        slot_miss = fmt("heading %.2f deg > %.1f deg", heading / kDeg, kSlotHeadingTol / kDeg);
      in_slot = slot_miss.empty();
    }
    row["slot"] = slot_j;
    const int hits = driven["contact_samples"].get<int>();
    if (hits > 0) {
      const json& d = driven["deepest"];
      fail("driven_collision",
           fmt("%.0f samples in contact, deepest %.3f m", hits, d["depth_m"].get<double>()) + " (" +
               d["body"].get<std::string>() + " in " + d["kind"].get<std::string>() + ")");
    }
    if (r.status != ExecutionStatus::Completed) {
      std::string where;
      if (!slot_j.is_null())
        where = fmt("stopped %.2f m along, %.2f m beside the slot pose",
                    slot_j["longitudinal_m"].get<double>(), slot_j["lateral_m"].get<double>());
      fail("executor:" + std::string(to_string(r.status)), where);
    }
    if (!m.success) {
      const ParkingSuccessCriteria& k = ep.criteria;
      std::vector<std::pair<std::string, std::string>> missed;
      auto over = [&](const char* name, double v, double lim, const char* unit) {
        if (!(v <= lim)) missed.emplace_back(name, fmt("%.3f > %.3f", v, lim) + " " + unit);
      };
      over("ef_lat", m.ef_lat_m, k.ef_lat, "m");
      over("ef_beta", m.ef_beta_deg, k.ef_beta / kDeg, "deg");
      over("ef_delta", m.ef_delta_deg, k.ef_delta / kDeg, "deg");
      over("mo_lat", m.mo_lat_m, k.mo_lat, "m");
      over("mae_lat", m.mae_lat_m, k.mae_lat, "m");
      std::string all;
      for (const auto& [n, d] : missed) all += (all.empty() ? "" : "; ") + n + " " + d;
      fail(missed.empty() ? "missed:success" : "missed:" + missed.front().first,
           missed.empty() ? "metrics.success false" : all);
    }
    if (!slot) fail("slot_miss:no_target_slot", sc.target_slot);
    if (!in_slot && slot)
      fail(slot_miss.rfind("lateral", 0) == 0 ? "slot_miss:lateral" : "slot_miss:heading",
           slot_miss);
    parked = drivable && m.success && hits == 0 && in_slot;
  } else {
    row["execution"] = nullptr;
    row["driven_collision"] = nullptr;
    row["slot"] = nullptr;
  }
  row["parked"] = parked;
  row["reason"] = parked ? json(nullptr) : json(reason.empty() ? "unknown" : reason);
  row["reason_detail"] = parked || detail.empty() ? json(nullptr) : json(detail);
  return row;
}

// --- Summary, recomputed from the rows alone (so a merge gives the same figures) ---

json summarize(const json& config, const json& rows) {
  json out = json::array();
  for (const auto& p : config["planners"]) {
    const std::string name = p.get<std::string>();
    int attempts = 0, planned = 0, claimed = 0, drivable = 0, executed = 0, parked = 0, met = 0;
    int collision_runs = 0, contact_samples = 0;
    std::set<std::string> cases;
    std::map<std::string, int> defect_plans, defect_occ, reasons;
    std::vector<double> e2e, e2e_cpu, first;
    std::map<std::string, std::vector<double>> figs;
    for (const auto& r : rows) {
      if (r["planner"] != name) continue;
      ++attempts;
      cases.insert(r["case"].get<std::string>());
      planned += r["planned"].get<bool>();
      claimed += r["drivable_claimed"].get<bool>();
      drivable += r["drivable"].get<bool>();
      parked += r["parked"].get<bool>();
      e2e.push_back(r["e2e_ms"].get<double>());
      if (r.contains("e2e_cpu_ms")) e2e_cpu.push_back(r["e2e_cpu_ms"].get<double>());
      if (!r["first_drivable_ms"].is_null()) first.push_back(r["first_drivable_ms"].get<double>());
      if (!r["reason"].is_null()) ++reasons[r["reason"].get<std::string>()];
      if (!r["check"].is_null())
        for (const char* k : kDefectKinds) {
          const int n = r["check"]["defects"][k].get<int>();
          defect_plans[k] += n > 0;
          defect_occ[k] += n;
        }
      if (r["execution"].is_null()) continue;
      ++executed;
      figs["reverse_m"].push_back(r["reverse_m"].get<double>());
      figs["direction_changes"].push_back(std::max(0, r["maneuvers"].get<int>() - 1));
      met += r["execution"]["success"].get<bool>();
      const int hits = r["driven_collision"]["contact_samples"].get<int>();
      collision_runs += hits > 0;
      contact_samples += hits;
      for (const char* f : {"ef_lat_m", "ef_beta_deg", "ef_delta_deg", "mo_lat_m", "mae_lat_m"})
        if (!r["execution"][f].is_null()) figs[f].push_back(r["execution"][f].get<double>());
      if (!r["slot"].is_null()) {
        figs["slot_lateral_m"].push_back(r["slot"]["lateral_m"].get<double>());
        figs["slot_heading_deg"].push_back(r["slot"]["heading_deg"].get<double>());
        figs["slot_longitudinal_m"].push_back(std::abs(r["slot"]["longitudinal_m"].get<double>()));
      }
    }
    auto rate = [&](int n) { return attempts ? static_cast<double>(n) / attempts : 0.0; };
    json defects = json::object(), errors = json::object();
    for (const char* k : kDefectKinds)
      defects[k] = {{"plans", defect_plans[k]}, {"occurrences", defect_occ[k]}};
    for (const char* f : kErrorFigures) {
      json d = dist(figs[f]);
      d.erase("mean");
      errors[f] = d;
    }
    out.push_back({{"planner", name},
                   {"cases", cases.size()},
                   {"attempts", attempts},
                   {"planned", planned},
                   {"drivable_claimed", claimed},
                   {"drivable", drivable},
                   {"executed", executed},
                   {"met_5_1", met},
                   {"parked", parked},
                   {"planned_rate", rate(planned)},
                   {"drivable_rate", rate(drivable)},
                   {"parked_rate", rate(parked)},
                   {"driven_collision_runs", collision_runs},
                   {"driven_contact_samples", contact_samples},
                   {"defects", defects},
                   {"e2e_ms", dist(e2e)},
                   {"e2e_cpu_ms", dist(e2e_cpu)},
                   {"first_drivable_ms", dist(first)},
                   {"errors", errors},
                   {"reasons", reasons}});
  }
  return out;
}

std::string markdown(const json& doc) {
  const json& cfg = doc["config"];
  std::ostringstream md;
  md << "| planner | attempts | planned | drivable (claimed) | met 5.1 | parked within 5.1 + slot "
        "| "
        "driven collisions | e2e planning mean / p50 / p95 [ms] | CPU mean / p50 / p95 [ms] | first "
        "drivable p50 [ms] |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  auto pct = [](const json& s, const char* n) {
    const int a = s["attempts"].get<int>();
    return fmt("%.1f %%", a ? 100.0 * s[n].get<int>() / a : 0.0) + " (" +
           std::to_string(s[n].get<int>()) + ")";
  };
  for (const auto& s : doc["summary"]) {
    md << "| " << s["planner"].get<std::string>() << " | " << s["attempts"].get<int>() << " | "
       << pct(s, "planned") << " | " << pct(s, "drivable") << " ("
       << s["drivable_claimed"].get<int>() << ") | " << pct(s, "met_5_1") << " | "
       << pct(s, "parked") << " | " << s["driven_collision_runs"].get<int>() << " | "
       << fmt("%.1f / %.1f / %.1f", s["e2e_ms"]["mean"].get<double>(),
              s["e2e_ms"]["p50"].get<double>(), s["e2e_ms"]["p95"].get<double>())
       << " | "
       << (s.contains("e2e_cpu_ms") && s["e2e_cpu_ms"]["n"].get<int>() > 0
               ? fmt("%.1f / %.1f / %.1f", s["e2e_cpu_ms"]["mean"].get<double>(),
                     s["e2e_cpu_ms"]["p50"].get<double>(), s["e2e_cpu_ms"]["p95"].get<double>())
               : std::string("-"))
       << " | "
       << (s["first_drivable_ms"]["n"].get<int>() > 0
               ? fmt("%.1f", s["first_drivable_ms"]["p50"].get<double>())
               : std::string("-"))
       << " |\n";
  }
  md << "\n| planner | figure | p50 | p95 | max |\n|---|---|---|---|---|\n";
  for (const auto& s : doc["summary"])
    for (const char* f : kErrorFigures) {
      const json& d = s["errors"][f];
      md << "| " << s["planner"].get<std::string>() << " | " << f << " | "
         << fmt("%.3f | %.3f | %.3f", d["p50"].get<double>(), d["p95"].get<double>(),
                d["max"].get<double>())
         << " |\n";
    }
  md << "\n| planner | plan defect | plans | occurrences |\n|---|---|---|---|\n";
  for (const auto& s : doc["summary"])
    for (const char* k : kDefectKinds)
      md << "| " << s["planner"].get<std::string>() << " | " << k << " | "
         << s["defects"][k]["plans"].get<int>() << " | "
         << s["defects"][k]["occurrences"].get<int>() << " |\n";
  md << "\n| planner | failure reason | count |\n|---|---|---|\n";
  for (const auto& s : doc["summary"]) {
    std::vector<std::pair<int, std::string>> h;
    for (const auto& [k, v] : s["reasons"].items()) h.emplace_back(-v.get<int>(), k);
    std::sort(h.begin(), h.end());
    for (const auto& [n, k] : h)
      md << "| " << s["planner"].get<std::string>() << " | " << k << " | " << -n << " |\n";
  }
  std::ostringstream head;
  head << "cases " << cfg["case_count"].get<int>() << " from " << cfg["scenes"].get<std::string>()
       << ", seeds " << cfg["seed"].get<std::uint64_t>() << ".."
       << cfg["seed"].get<std::uint64_t>() + cfg["runs"].get<std::uint64_t>() - 1 << ", budget "
       << cfg["budget_ms"].get<double>() << " ms, " << cfg["plant"].get<std::string>() << " plant";
  if (!doc["shard"].is_null())
    head << ", shard " << doc["shard"]["index"].get<int>() << "/"
         << doc["shard"]["count"].get<int>();
  return head.str() + "\n\n" + md.str();
}

class Progress {
 public:
  explicit Progress(std::size_t total) : total_(std::max<std::size_t>(1, total)), tty_(isatty(2)) {}
  void step(const std::string& what) {
    ++done_;
    if (tty_) {
      const int width = 40;
      const int filled = static_cast<int>(width * done_ / total_);
      std::fprintf(stderr, "\r[%-*s] %zu/%zu %-40.40s", width, std::string(filled, '#').c_str(),
                   done_, total_, what.c_str());
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      // One line per 10 %: logs of container jobs stay short.
      const std::size_t tenth = 10 * done_ / total_;
      if (tenth > last_tenth_) {
        last_tenth_ = tenth;
        std::fprintf(stderr, "bench park: %zu/%zu (%zu %%)\n", done_, total_, 10 * tenth);
      }
    }
    std::fflush(stderr);
  }

 private:
  std::size_t total_, done_ = 0, last_tenth_ = 0;
  bool tty_;
};

void write_outputs(const json& doc, const std::string& json_path,
                   const std::string& markdown_path) {
  const std::string md = markdown(doc);
  std::fputs(md.c_str(), stdout);
  std::vector<std::pair<std::string, std::string>> files;
  if (!json_path.empty()) files.emplace_back(json_path, doc.dump(1) + "\n");
  if (!markdown_path.empty()) files.emplace_back(markdown_path, md);
  io::write_files_atomically(files);
}

json sort_rows(const json& config, json rows) {
  std::map<std::string, std::size_t> order;
  for (std::size_t i = 0; i < config["planners"].size(); ++i)
    order[config["planners"][i].get<std::string>()] = i;
  std::vector<json> v(rows.begin(), rows.end());
  std::stable_sort(v.begin(), v.end(), [&](const json& a, const json& b) {
    const auto ka = std::make_tuple(order[a["planner"].get<std::string>()],
                                    a["case"].get<std::string>(), a["seed"].get<std::uint64_t>());
    const auto kb = std::make_tuple(order[b["planner"].get<std::string>()],
                                    b["case"].get<std::string>(), b["seed"].get<std::uint64_t>());
    return ka < kb;
  });
  return json(v);
}

int merge(const std::vector<std::string>& files, const std::string& json_path,
          const std::string& markdown_path) {
  json config, rows = json::array(), shards = json::array();
  std::set<int> seen;
  int count = -1;
  std::string first_file;
  for (const std::string& f : files) {
    std::ifstream in(f);
    if (!in) throw std::runtime_error("--merge: cannot read " + f);
    json d;
    try {
      d = json::parse(in);
    } catch (const std::exception& e) {
      throw std::runtime_error("--merge: " + f + ": not JSON (" + e.what() + ")");
    }
    if (!d.is_object() || !d.contains("config") || !d.contains("rows"))
      throw std::runtime_error("--merge: " + f + ": not a bench park output (no config/rows)");
    if (config.is_null()) {
      config = d["config"];
      first_file = f;
    } else {
      for (const auto& [k, v] : config.items())
        if (!d["config"].contains(k) || d["config"][k] != v)
          throw std::runtime_error("--merge: " + f + " differs from " + first_file +
                                   " in config field '" + k + "' (" +
                                   (d["config"].contains(k) ? d["config"][k].dump() : "missing") +
                                   " vs " + v.dump() + ")");
      for (const auto& [k, v] : d["config"].items())
        if (!config.contains(k))
          throw std::runtime_error("--merge: " + f + " differs from " + first_file +
                                   " in config field '" + k + "' (missing in " + first_file + ")");
    }
    const json& s = d["shard"];
    const int idx = s.is_null() ? 0 : s["index"].get<int>();
    const int n = s.is_null() ? 1 : s["count"].get<int>();
    if (count >= 0 && n != count)
      throw std::runtime_error("--merge: " + f + " is a shard of " + std::to_string(n) +
                               ", the others of " + std::to_string(count) + " (field 'shard')");
    count = n;
    if (!seen.insert(idx).second)
      throw std::runtime_error("--merge: shard " + std::to_string(idx) + "/" + std::to_string(n) +
                               " given twice (" + f + ")");
    shards.push_back(std::to_string(idx) + "/" + std::to_string(n));
    for (const auto& r : d["rows"]) rows.push_back(r);
  }
  if (static_cast<int>(seen.size()) != count)
    std::fprintf(stderr, "dockpilot bench park: --merge: %zu of %d shards given\n", seen.size(),
                 count);
  rows = sort_rows(config, rows);
  json doc = {{"config", config}, {"shard", nullptr}, {"merged_shards", shards}};
  doc["summary"] = summarize(config, rows);
  doc["rows"] = rows;
  write_outputs(doc, json_path, markdown_path);
  return 0;
}

}  // namespace

int run_bench_park(const std::vector<std::string>& args) {
  BenchConfig cfg;
  std::optional<Shard> shard;
  std::string json_path, markdown_path;
  std::vector<std::string> merge_files;
  bool merging = false, run_option = false;
  const int rc = parse_arguments("bench park", park_usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return park_usage(), false;
      const bool is_run_option = !c.is("--json") && !c.is("--markdown") && !c.is("--merge");
      if (c.is_option() && is_run_option) run_option = true;
      if (c.is("--json"))
        json_path = c.value();
      else if (c.is("--markdown"))
        markdown_path = c.value();
      else if (c.is("--merge"))
        merging = true;
      else if (c.is("--planners")) {
        cfg.planners = c.list_value();
        for (const auto& p : cfg.planners)
          if (!io::is_planner_name(p))
            throw std::invalid_argument("--planners: unknown planner '" + p +
                                        "' (expected cascade, iam or clrrt)");
        std::set<std::string> u(cfg.planners.begin(), cfg.planners.end());
        if (u.size() != cfg.planners.size())
          throw std::invalid_argument("--planners: a planner is named twice");
      } else if (c.is("--scenes"))
        cfg.scenes = c.value();
      else if (c.is("--cases"))
        cfg.cases = c.list_value();
      else if (c.is("--runs"))
        cfg.runs = c.int_value(1, 1000);
      else if (c.is("--seed"))
        cfg.seed = c.unsigned_value();
      else if (c.is("--budget-ms"))
        cfg.budget_ms = c.positive_value();
      else if (c.is("--search-threads"))
        cfg.search_threads = c.int_value(1, 2);
      else if (c.is("--plant")) {
        cfg.plant = c.value();
        if (cfg.plant != "lagged" && cfg.plant != "kinematic")
          throw std::invalid_argument("--plant: expected lagged or kinematic, got '" + cfg.plant +
                                      "'");
      } else if (c.is("--shard"))
        shard = parse_shard(c.value());
      else if (merging && !c.is_option())
        merge_files.push_back(c.arg());
      else
        c.reject();
    }
    if (merging) {
      if (run_option)
        throw std::invalid_argument(
            "--merge: takes only shard files, --json and --markdown (the config comes from the "
            "shards)");
      if (merge_files.empty()) throw std::invalid_argument("--merge: no shard file given");
      if (json_path.empty()) throw std::invalid_argument("--merge: --json OUT.json is required");
    }
    return true;
  });
  if (rc >= 0) return rc;
  try {
    if (merging) return merge(merge_files, json_path, markdown_path);
    // Relative to the working directory first, then to the data directory (the source tree of
    // a build tree, or an installed prefix's share/dockpilot).
    const fs::path dir = io::resolve_data_path(cfg.scenes);
    if (!fs::is_directory(dir)) throw std::runtime_error("--scenes: no directory " + cfg.scenes);
    std::vector<std::string> stems;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".json") stems.push_back(e.path().stem().string());
    std::sort(stems.begin(), stems.end());
    if (!cfg.cases.empty()) {
      for (const auto& c : cfg.cases)
        if (!std::binary_search(stems.begin(), stems.end(), c))
          throw std::runtime_error("--cases: no scenario '" + c + "' in " + cfg.scenes);
      std::vector<std::string> picked(cfg.cases.begin(), cfg.cases.end());
      std::sort(picked.begin(), picked.end());
      picked.erase(std::unique(picked.begin(), picked.end()), picked.end());
      stems = picked;
    }
    if (stems.empty()) throw std::runtime_error("--scenes: no scenario file in " + cfg.scenes);
    const std::size_t case_count = stems.size();
    if (shard) {
      std::vector<std::string> mine;
      for (std::size_t i = 0; i < stems.size(); ++i)
        if (static_cast<int>(i % shard->count) == shard->index) mine.push_back(stems[i]);
      stems = mine;
    }
    json config = {{"planners", cfg.planners},
                   {"scenes", cfg.scenes},
                   {"cases", cfg.cases.empty() ? json(nullptr) : json(cfg.cases)},
                   {"case_count", case_count},
                   {"runs", cfg.runs},
                   {"seed", cfg.seed},
                   {"budget_ms", cfg.budget_ms},
                   {"search_threads", cfg.search_threads},
                   {"plant", cfg.plant}};
    Progress progress(cfg.planners.size() * stems.size() * static_cast<std::size_t>(cfg.runs));
    json rows = json::array();
    for (const std::string& planner : cfg.planners)
      for (const std::string& stem : stems) {
        const Scenario sc = load_scenario_file(dir / (stem + ".json"));
        const TwoLevelCollisionChecker chk(sc);
        const ExactCollisionReference exact(sc);
        for (int k = 0; k < cfg.runs; ++k) {
          rows.push_back(run_attempt(cfg, planner, stem, sc, chk, exact,
                                     cfg.seed + static_cast<std::uint64_t>(k)));
          progress.step(planner + " " + stem);
        }
      }
    json doc = {
        {"config", config},
        {"shard", shard ? json{{"index", shard->index}, {"count", shard->count}} : json(nullptr)}};
    doc["summary"] = summarize(config, rows);
    doc["rows"] = rows;
    write_outputs(doc, json_path, markdown_path);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot bench park: %s\n", e.what());
    return 2;
  }
}

}  // namespace dockpilot::cli
