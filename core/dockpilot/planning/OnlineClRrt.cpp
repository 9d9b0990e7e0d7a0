#include "dockpilot/planning/OnlineClRrt.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dockpilot/planning/BranchSimulator.hpp"
#include "dockpilot/planning/ClRrtPathPlanner.hpp"
#include "dockpilot/planning/ClRrtSearch.hpp"
#include "dockpilot/planning/PortableRandom.hpp"
#include "dockpilot/scene/SceneGeometry.hpp"

namespace dockpilot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const OnlineClRrtParams& validated(const OnlineClRrtParams& p) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("OnlineClRrtParams::") + name + ": must be > 0");
  };
  positive(p.node_cell, "node_cell");
  positive(p.check_spacing, "check_spacing");
  positive(p.time_step, "time_step");
  positive(p.horizon, "horizon");
  positive(p.comfort_decel, "comfort_decel");
  positive(p.emergency_decel, "emergency_decel");
  if (!(p.switch_after >= 0.0) || !std::isfinite(p.switch_after))
    throw std::invalid_argument("OnlineClRrtParams::switch_after: must be >= 0");
  if (!(p.init_drivable_wait >= 0.0) || !std::isfinite(p.init_drivable_wait))
    throw std::invalid_argument("OnlineClRrtParams::init_drivable_wait: must be >= 0");
  if (p.emergency_decel < p.comfort_decel)
    throw std::invalid_argument("OnlineClRrtParams::emergency_decel: must be >= comfort_decel");
  if (p.max_candidates < 1) throw std::invalid_argument("OnlineClRrtParams::max_candidates: >= 1");
  if (p.keep_nodes < 1 || p.max_nodes < p.keep_nodes)
    throw std::invalid_argument("OnlineClRrtParams::keep_nodes: must be in [1, max_nodes]");
  if (p.iterations_per_update < 0 || p.init_iterations_per_update < 1)
    throw std::invalid_argument("OnlineClRrtParams: iteration budgets must be >= 0 / >= 1");
  return p;
}

// Largest displacement of any footprint point between two configurations: a rigid motion moves
// the points of a rectangle at most as far as its farthest-moving corner (the displacement is a
// convex function of the point).
double footprint_displacement(const BodyRects& a, const BodyRects& b) {
  double d = 0.0;
  const auto ta = a.truck.corners(), tb = b.truck.corners();
  const auto ra = a.trailer.corners(), rb = b.trailer.corners();
  for (int i = 0; i < 4; ++i) {
    d = std::max(d, std::hypot(ta[i].x - tb[i].x, ta[i].y - tb[i].y));
    d = std::max(d, std::hypot(ra[i].x - rb[i].x, ra[i].y - rb[i].y));
  }
  return d;
}

double end_time(const Plan& p) {
  for (auto m = p.maneuvers.rbegin(); m != p.maneuvers.rend(); ++m)
    if (!m->samples.empty()) return m->samples.back().t;
  return 0.0;
}

Aabb bodies_box(const BodyRects& b) {
  return b.truck.aabb().merged(b.trailer.aabb());
}

}  // namespace

const char* to_string(OnlineAction a) {
  switch (a) {
    case OnlineAction::Continue:
      return "continue";
    case OnlineAction::Switched:
      return "switched";
    case OnlineAction::SmoothStop:
      return "smooth_stop";
    case OnlineAction::EmergencyStop:
      return "emergency_stop";
  }
  return "unknown";
}

const char* to_string(OnlineReason r) {
  switch (r) {
    case OnlineReason::None:
      return "none";
    case OnlineReason::Resumed:
      return "resumed";
    case OnlineReason::NoTrajectory:
      return "no_trajectory";
    case OnlineReason::PredictedCollision:
      return "predicted_collision";
    case OnlineReason::NoFeasibleTrajectory:
      return "no_feasible_trajectory";
  }
  return "unknown";
}

OnlineClRrt::OnlineClRrt(const VehicleParams& vehicle, const OnlineClRrtParams& params,
                         const ClRrtProblem& problem, const StateValidityChecker& static_checker,
                         const SafetyZones& safety, std::uint64_t seed)
    : vehicle_(vehicle),
      params_(validated(params)),
      problem_(problem),
      static_checker_(static_checker),
      safety_(safety),
      footprint_(vehicle),
      zone_checker_(static_checker, footprint_) {
  ClRrtPlanner check(vehicle, params.planner);  // validates the tree parameters
  // Candidates get a short Algorithm 3 pass: a control frame cannot afford the offline one.
  ClRrtParams tree = params_.planner;
  tree.max_shortcut_attempts = params_.candidate_shortcuts;
  tree.optimize = tree.optimize && params_.candidate_shortcuts > 0;
  optimize_ = tree.optimize;
  search_ = std::make_unique<ClRrtSearch>(vehicle_, tree, problem_, zone_checker_, seed);
  search_->reset_tree();
  truck_ = to_truck_axle(problem.truck_target, vehicle_);
}

OnlineClRrt::~OnlineClRrt() = default;

bool OnlineClRrt::ZoneChecker::zone_free(const TruckAxleState& s) const {
  if (objects == nullptr || objects->dynamic_count() == 0) return true;
  const BodyRects b = fp_.pose(s);
  const int n = std::max(1, static_cast<int>(std::ceil(horizon / 0.5)));
  // Between the samples an object moves at most its speed bound times half a step.
  const double grow = 0.5 * objects->max_dynamic_speed() * horizon / n;
  for (int k = 0; k <= n; ++k)
    if (objects->dynamic_collides(b, now + horizon * k / n, grow)) return false;
  return true;
}

bool OnlineClRrt::ZoneChecker::is_valid(const TruckAxleState& s) const {
  return static_.is_valid(s) && zone_free(s);
}

bool OnlineClRrt::ZoneChecker::is_motion_valid(const TruckAxleState& a, double ta,
                                               const TruckAxleState& b, double tb) const {
  // Steps of a branch are short (0.28 m): the end pose stands for the step here, the swept
  // check is the static one.
  return static_.is_motion_valid(a, ta, b, tb) && zone_free(b);
}

std::int64_t OnlineClRrt::cell_key(double x, double y) const {
  const auto ix = static_cast<std::int64_t>(std::floor(x / params_.node_cell));
  const auto iy = static_cast<std::int64_t>(std::floor(y / params_.node_cell));
  return (ix << 32) ^ (iy & 0xffffffffLL);
}

void OnlineClRrt::index_new_nodes() {
  // 4.3.3.1: every node is entered in the cells its incoming branch passes (truck rear axle and
  // trailer axle traces), so an object zone over any of them finds the node.
  const auto& nodes = search_->nodes();
  for (; indexed_upto_ < nodes.size(); ++indexed_upto_) {
    const ClRrtSearch::Node& n = nodes[indexed_upto_];
    const int id = static_cast<int>(indexed_upto_);
    std::vector<std::int64_t> keys;
    auto add = [&](const TruckAxleState& s) {
      keys.push_back(cell_key(s.x, s.y));
      const TrailerAxleState t = to_trailer_axle(s, vehicle_);
      keys.push_back(cell_key(t.x, t.y));
    };
    if (n.branch >= 0)
      for (const TruckAxleState& s : search_->branches()[static_cast<std::size_t>(n.branch)].states)
        add(s);
    else
      add(n.s);
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (std::int64_t k : keys) cell_nodes_[k].push_back(id);
  }
}

int OnlineClRrt::remove_in_zones(double now_s, const std::vector<DynamicObstacle>& objects) {
  last_removed_.clear();
  int removed = 0;
  const auto& nodes = search_->nodes();
  // The traces indexed are axle points: grow the zone by the farthest footprint point from its
  // axle across the body (half width), so a body overlapping the zone has its axle trace inside.
  const double body = 0.5 * std::max(vehicle_.truck.width, vehicle_.trailer.width);
  const int steps = std::max(1, static_cast<int>(std::ceil(params_.zone_horizon / 0.5)));
  for (const DynamicObstacle& o : objects) {
    double margin = safety_.margin(o.type) + body;
    if (o.prediction.empty()) margin += safety_.unpredicted_extra;
    std::vector<std::int64_t> keys;
    for (int k = 0; k <= steps; ++k) {
      const double t = now_s + params_.zone_horizon * k / steps;
      const std::vector<Point2> poly = shape_polygon(o.shape, pose_at(o, t));
      Aabb box = aabb_of(poly.data(), static_cast<int>(poly.size())).grown(margin);
      for (double x = std::floor(box.min_x / params_.node_cell) * params_.node_cell; x <= box.max_x;
           x += params_.node_cell)
        for (double y = std::floor(box.min_y / params_.node_cell) * params_.node_cell;
             y <= box.max_y; y += params_.node_cell)
          keys.push_back(cell_key(x + 0.5 * params_.node_cell, y + 0.5 * params_.node_cell));
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (std::int64_t k : keys) {
      auto it = cell_nodes_.find(k);
      if (it == cell_nodes_.end()) continue;
      for (int id : it->second) {
        if (id == 0 || !nodes[static_cast<std::size_t>(id)].alive) continue;
        last_removed_.push_back(
            {nodes[static_cast<std::size_t>(id)].s.x, nodes[static_cast<std::size_t>(id)].s.y});
        removed += search_->remove_subtree(id);
      }
      cell_nodes_.erase(it);
    }
  }
  return removed;
}

int OnlineClRrt::sample_tree(const TruckAxleState& truck) {
  // 4.3.3.2: keep keep_nodes nodes drawn with a normal weight about the truck, plus their paths
  // to the root; remove the rest. Deterministic: the draw uses a generator seeded by the tree.
  if (search_->alive_count() <= params_.max_nodes) return 0;
  const auto& nodes = search_->nodes();
  std::vector<int> alive;
  std::vector<double> w;
  double total = 0.0;
  const double s2 = 2.0 * params_.keep_sigma * params_.keep_sigma;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (!nodes[i].alive) continue;
    const double d2 = (nodes[i].s.x - truck.x) * (nodes[i].s.x - truck.x) +
                      (nodes[i].s.y - truck.y) * (nodes[i].s.y - truck.y);
    alive.push_back(static_cast<int>(i));
    w.push_back(std::exp(-d2 / s2) + 1e-6);
    total += w.back();
  }
  PortableRandom rng(static_cast<std::uint64_t>(search_->total_nodes()) * 0x9E3779B97F4A7C15ULL);
  std::vector<std::uint8_t> keep(nodes.size(), 0);
  keep[0] = 1;
  // Systematic weighted draw of keep_nodes nodes (one uniform offset, then equal strides).
  const double stride = total / params_.keep_nodes;
  double next = rng.uniform() * stride, acc = 0.0;
  for (std::size_t k = 0; k < alive.size(); ++k) {
    acc += w[k];
    if (acc < next) continue;
    while (next <= acc) next += stride;
    for (int id = alive[k]; id >= 0 && !keep[static_cast<std::size_t>(id)];
         id = nodes[static_cast<std::size_t>(id)].parent)
      keep[static_cast<std::size_t>(id)] = 1;
  }
  int removed = 0;
  for (int id : alive)
    if (nodes[static_cast<std::size_t>(id)].alive && !keep[static_cast<std::size_t>(id)] &&
        keep[static_cast<std::size_t>(nodes[static_cast<std::size_t>(id)].parent)])
      removed += search_->remove_subtree(id);
  return removed;
}

Plan OnlineClRrt::raw_plan(const std::vector<ClRrtManeuver>& maneuvers) const {
  ClRrtResult r;
  r.status = PlanStatus::Solved;
  r.maneuvers = maneuvers;
  return ClRrtPathPlanner::to_plan(r, vehicle_, "online_clrrt");
}

std::optional<Plan> OnlineClRrt::post_process(const Plan& raw, const TruckAxleState& start,
                                              ConnectionMode mode) const {
  // The offline chain (1.4), the same steps as a plan from `dockpilot plan` / the daemon.
  PostProcessed pp = PlanPostProcessor(params_.speed, {}, {}, mode)
                         .process(raw, static_checker_, to_trailer_axle(start, vehicle_));
  if (!pp.drivable || pp.plan.maneuvers.empty()) return std::nullopt;
  return std::move(pp.plan);
}

std::optional<Plan> OnlineClRrt::make_plan(const Plan& raw, const TruckAxleState& start,
                                           double now_s, bool* rolled) const {
  if (rolled) *rolled = false;
  if (!params_.post_process) {
    Plan plan = raw;
    apply_speed_profile(plan, params_.speed);
    return plan;
  }
  std::optional<Plan> plan = post_process(raw, start, params_.connection);
  if (rolled) *rolled = plan && params_.connection == ConnectionMode::Rollout;
  if (!params_.merging_fallback || params_.connection == ConnectionMode::Merging) return plan;
  if (plan && !first_conflict(*plan, 0, 0, now_s, true)) {
    // A rollout whose steering saturates its rate somewhere gets a maneuver's cruise speed
    // capped there (the profile leaves the controllers 60 % of the rate): a plan several times
    // slower than the tree's own is not the better one to drive.
    if (params_.fallback_slowdown <= 0.0) return plan;
    std::optional<Plan> merged = post_process(raw, start, ConnectionMode::Merging);
    if (merged && end_time(*plan) > params_.fallback_slowdown * end_time(*merged)) {
      if (rolled) *rolled = false;
      return merged;
    }
    return plan;
  }
  std::optional<Plan> merged = post_process(raw, start, ConnectionMode::Merging);
  if (merged && rolled) *rolled = false;
  return merged ? merged : plan;
}

bool OnlineClRrt::near(const TruckAxleState& a, const TruckAxleState& b, Direction dir) const {
  const ClRrtGoalTolerance& tol =
      dir == Direction::Forward ? params_.planner.goal_forward : params_.planner.goal_reverse;
  const Pose2 pa = guidance_pose(a, vehicle_, dir), pb = guidance_pose(b, vehicle_, dir);
  return std::hypot(pa.x - pb.x, pa.y - pb.y) <= tol.distance &&
         std::abs(wrap_angle(a.beta - b.beta)) <= tol.beta &&
         std::abs(wrap_angle(a.delta - b.delta)) <= tol.delta;
}

void OnlineClRrt::track(const OnlineTruckState& truck) {
  if (!current_) return;
  const auto& ms = current_->maneuvers;
  int k = std::clamp(truck.maneuver >= 0 ? truck.maneuver : cursor_.maneuver, 0,
                     static_cast<int>(ms.size()) - 1);
  int from = k == cursor_.maneuver ? cursor_.sample : 0;
  if (k < cursor_.maneuver) {  // the follower never goes back; keep the cursor monotonic
    k = cursor_.maneuver;
    from = cursor_.sample;
  }
  const auto& s = ms[static_cast<std::size_t>(k)].samples;
  // Nearest truck-axle sample in a window ahead of the last one (the truck never drives back
  // along a maneuver).
  int best = std::min(from, static_cast<int>(s.size()) - 1);
  double bd = kInf;
  for (int i = best; i < static_cast<int>(s.size()) && i < from + 400; ++i) {
    const double d = std::hypot(s[static_cast<std::size_t>(i)].x_truck - truck.state.x,
                                s[static_cast<std::size_t>(i)].y_truck - truck.state.y);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  // Without a hint, step to the next maneuver once the truck stands at this one's end.
  if (truck.maneuver < 0 && best + 1 >= static_cast<int>(s.size()) &&
      k + 1 < static_cast<int>(ms.size()) && std::abs(truck.speed) < params_.standstill_speed) {
    ++k;
    best = 0;
  }
  cursor_ = {k, best};
}

TruckAxleState OnlineClRrt::pose_ahead(double distance) const {
  const auto& ms = current_->maneuvers;
  const auto& s = ms[static_cast<std::size_t>(cursor_.maneuver)].samples;
  // Within the current maneuver only: a stop happens before any direction change anyway.
  const double target = s[static_cast<std::size_t>(cursor_.sample)].s + distance;
  std::size_t i = static_cast<std::size_t>(cursor_.sample);
  while (i + 1 < s.size() && s[i + 1].s <= target) ++i;
  return s[i].truck_state();
}

std::optional<OnlineClRrt::Conflict> OnlineClRrt::first_conflict(const Plan& plan, int maneuver,
                                                                 int sample, double now_s,
                                                                 bool standing) const {
  if (!objects_ || objects_->dynamic_count() == 0 || plan.maneuvers.empty()) return std::nullopt;
  const auto& ms = plan.maneuvers;
  // Objects' swept boxes over the horizon: a cheap first test per checked pose.
  struct ObjectView {
    const DynamicObstacle* o;
    ObstacleChecker checker;
    Aabb swept;
  };
  std::vector<ObjectView> views;
  const double dt = params_.time_step;
  for (const DynamicObstacle& o : object_list_) {
    ObstacleChecker c({}, {o}, safety_);
    double margin = safety_.margin(o.type) + (o.prediction.empty() ? safety_.unpredicted_extra : 0);
    const int n = std::max(1, static_cast<int>(std::ceil(params_.horizon / 0.5)));
    Aabb box{};
    for (int k = 0; k <= n; ++k) {
      const std::vector<Point2> poly =
          shape_polygon(o.shape, pose_at(o, now_s + params_.horizon * k / n));
      const Aabb b = aabb_of(poly.data(), static_cast<int>(poly.size()));
      box = k == 0 ? b : box.merged(b);
    }
    for (const TimedPose& p : o.prediction)
      if (p.t > now_s && p.t < now_s + params_.horizon) {
        const std::vector<Point2> poly = shape_polygon(o.shape, p.pose);
        box = box.merged(aabb_of(poly.data(), static_cast<int>(poly.size())));
      }
    // Between the 0.5 s samples an object moves at most its speed bound times 0.25 s.
    box = box.grown(margin + 0.25 * c.max_dynamic_speed());
    views.push_back({&o, std::move(c), box});
  }
  const double obj_speed = objects_->max_dynamic_speed();
  const double inflation = params_.check_spacing + 0.5 * obj_speed * dt;
  const double extra_late = standing ? params_.resume_delay : 0.0;

  double tau = 0.0, dist = 0.0;
  for (int k = maneuver; k < static_cast<int>(ms.size()); ++k) {
    const auto& s = ms[static_cast<std::size_t>(k)].samples;
    if (s.empty()) continue;
    int i = k == maneuver ? std::clamp(sample, 0, static_cast<int>(s.size()) - 1) : 0;
    if (k > maneuver) {
      // Standstill at the direction change (re-steering): the profile's clock includes it.
      const auto& prev = ms[static_cast<std::size_t>(k - 1)].samples;
      const double gap = prev.empty() ? 0.0 : s.front().t - prev.back().t;
      tau += gap > 0.0 ? gap : 3.0;
    }
    while (i < static_cast<int>(s.size())) {
      // One checked pose covers the following samples until the footprint has moved by
      // check_spacing; the window spans their nominal times.
      const PlanSample& ref = s[static_cast<std::size_t>(i)];
      const BodyRects rb = footprint_.pose(ref.truck_state());
      const double tau0 = tau, dist0 = dist;
      int j = i + 1;
      for (; j < static_cast<int>(s.size()); ++j) {
        const PlanSample& a = s[static_cast<std::size_t>(j - 1)];
        const PlanSample& b = s[static_cast<std::size_t>(j)];
        if (footprint_displacement(rb, footprint_.pose(b.truck_state())) > params_.check_spacing)
          break;
        const double ds = std::abs(b.s - a.s);
        const double step_t = b.t - a.t;
        tau += step_t > 1e-9 ? step_t : ds / std::max(0.3, std::abs(a.v) + std::abs(b.v));
        dist += ds;
      }
      const bool last_of_plan =
          j >= static_cast<int>(s.size()) && k + 1 == static_cast<int>(ms.size());
      double t_lo = std::max(0.0, tau0 - params_.early - params_.early_rate * tau0);
      double t_hi = tau + params_.late + params_.late_rate * tau + extra_late;
      if (j >= static_cast<int>(s.size()) && !last_of_plan) {
        // The maneuver end: the truck stands here until the next maneuver starts.
        const auto& nxt = ms[static_cast<std::size_t>(k + 1)].samples;
        const double gap = nxt.empty() ? 0.0 : nxt.front().t - s.back().t;
        t_hi += gap > 0.0 ? gap : 3.0;
      }
      if (last_of_plan) t_hi = params_.horizon;  // parked: stands there for good
      if (t_lo > params_.horizon) return std::nullopt;
      t_hi = std::min(t_hi, params_.horizon);
      const BodyRects grown{rb.truck.grown(inflation), rb.trailer.grown(inflation)};
      const Aabb box = bodies_box(grown);
      for (const ObjectView& v : views) {
        if (!box.overlaps(v.swept)) continue;
        for (double t = t_lo; t <= t_hi + 1e-9; t += dt)
          if (v.checker.dynamic_collides(grown, now_s + t)) return Conflict{dist0, tau0, v.o->id};
      }
      if (j < static_cast<int>(s.size())) {
        // Step onto sample j (which starts the next checked group).
        const PlanSample& a = s[static_cast<std::size_t>(j - 1)];
        const PlanSample& b = s[static_cast<std::size_t>(j)];
        const double ds = std::abs(b.s - a.s);
        const double step_t = b.t - a.t;
        tau += step_t > 1e-9 ? step_t : ds / std::max(0.3, std::abs(a.v) + std::abs(b.v));
        dist += ds;
      }
      i = j;
    }
  }
  return std::nullopt;
}

bool OnlineClRrt::standing_safe(const TruckAxleState& s, double from_s) const {
  if (!objects_ || objects_->dynamic_count() == 0) return true;
  const BodyRects b = footprint_.pose(s);
  const double grow = 0.5 * objects_->max_dynamic_speed() * params_.time_step;
  const double end = from_s + params_.horizon;
  for (double t = from_s; t <= end + 1e-9; t += params_.time_step)
    if (objects_->dynamic_collides(b, t, grow)) return false;
  return true;
}

void OnlineClRrt::grow(int iterations, const StopCondition& stop, OnlineStats& stats) {
  auto& found = search_->solutions();
  for (int it = 0; it < iterations; ++it) {
    if (stop.stop_requested()) break;
    ++stats.iterations;
    ++init_iterations_;
    const int id = search_->expand();
    if (id >= 0) search_->try_goal(id);
  }
  search_->try_goal(search_->base());
  index_new_nodes();
  if (found.empty()) return;
  // New solutions end at the current goal: they become candidates, cheapest kept.
  for (ClRrtSearch::Solution& sol : found) {
    ClRrtSearch::Solution best = std::move(sol);
    if (optimize_) best = search_->optimize(std::move(best), stop);
    OnlineCandidate c;
    c.raw = raw_plan(search_->to_maneuvers(best));
    std::optional<Plan> plan = make_plan(c.raw, search_->truck_target(), now_, &c.rolled);
    if (!plan) continue;
    c.plan = std::move(*plan);
    c.start = search_->truck_target();
    c.cost = best.cost;
    candidates_.push_back(std::move(c));
    ++stats.new_candidates;
  }
  found.clear();
  index_new_nodes();
  // Rolled-out candidates first (the drive was predicted), each kind cheapest first.
  std::stable_sort(candidates_.begin(), candidates_.end(),
                   [](const OnlineCandidate& a, const OnlineCandidate& b) {
                     if (a.rolled != b.rolled) return a.rolled;
                     return a.cost < b.cost;
                   });
  if (static_cast<int>(candidates_.size()) > params_.max_candidates)
    candidates_.resize(static_cast<std::size_t>(params_.max_candidates));
}

void OnlineClRrt::adopt(Plan trajectory) {
  bool samples = false;
  for (const Maneuver& m : trajectory.maneuvers) samples |= !m.samples.empty();
  if (!trajectory.solved() || !samples)
    throw std::invalid_argument("OnlineClRrt::adopt: the trajectory must be solved, with samples");
  current_ = std::move(trajectory);
  cursor_ = {};
  candidates_.clear();
  stopped_for_conflict_ = false;
  blocked_since_ = -1.0;
}

std::optional<OnlineClRrt::Rest> OnlineClRrt::rest_of_current() const {
  if (!current_) return std::nullopt;
  Rest rest;
  rest.plan = *current_;
  rest.plan.maneuvers.clear();
  rest.first_maneuver = -1;
  for (int k = cursor_.maneuver; k < static_cast<int>(current_->maneuvers.size()); ++k) {
    Maneuver m = current_->maneuvers[static_cast<std::size_t>(k)];
    if (k == cursor_.maneuver) {
      const std::size_t from = static_cast<std::size_t>(std::max(0, cursor_.sample));
      if (from + 2 >= m.samples.size()) continue;  // nothing left of it worth driving
      m.samples.erase(m.samples.begin(), m.samples.begin() + static_cast<long>(from));
      const double s0 = m.samples.front().s;
      for (PlanSample& p : m.samples) p.s -= s0;
      if (!m.reference.empty()) {
        // The controllers' reference from the point nearest the truck's guidance point on.
        const bool fwd = m.direction == Direction::Forward;
        const PlanSample& g = m.samples.front();
        const double gx = fwd ? g.x_truck : g.x_trailer, gy = fwd ? g.y_truck : g.y_trailer;
        std::size_t best = 0;
        double bd = kInf;
        for (std::size_t i = 0; i < m.reference.size(); ++i) {
          const PlanSample& r = m.reference[i];
          const double d = std::hypot((fwd ? r.x_truck : r.x_trailer) - gx,
                                      (fwd ? r.y_truck : r.y_trailer) - gy);
          if (d < bd) {
            bd = d;
            best = i;
          }
        }
        if (best + 2 >= m.reference.size()) best = m.reference.size() - 2;
        m.reference.erase(m.reference.begin(), m.reference.begin() + static_cast<long>(best));
        const double r0 = m.reference.front().s;
        for (PlanSample& p : m.reference) p.s -= r0;
      }
    }
    if (rest.first_maneuver < 0) rest.first_maneuver = k;
    rest.plan.maneuvers.push_back(std::move(m));
  }
  if (rest.first_maneuver < 0) rest.first_maneuver = static_cast<int>(current_->maneuvers.size());
  apply_speed_profile(rest.plan, params_.speed);
  return rest;
}

std::vector<ClRrtTreeEdge> OnlineClRrt::tree() const {
  return tree_edges(*search_);
}

OnlineVerdict OnlineClRrt::update(double now_s, const OnlineTruckState& truck,
                                  const std::vector<DynamicObstacle>& objects,
                                  const StopCondition& stop) {
  OnlineVerdict v;
  object_list_ = objects;
  objects_ =
      std::make_unique<ObstacleChecker>(std::vector<StaticObstacle>{}, object_list_, safety_);
  zone_checker_.objects = objects_.get();
  zone_checker_.now = now_s;
  zone_checker_.horizon = params_.zone_horizon;
  truck_ = truck.state;
  speed_ = truck.speed;
  now_ = now_s;
  const bool standing = std::abs(truck.speed) <= params_.standstill_speed;

  // 1. + 2. Tree update and tree sampling. A tree whose straight slot approach was removed
  // (an object's zone covered it) can no longer grow: it restarts from the slot itself, without
  // the straight approach, so that trajectories around an object standing there can be found.
  if (!search_->nodes()[static_cast<std::size_t>(search_->base())].alive) {
    search_->reset_tree(false);
    cell_nodes_.clear();
    indexed_upto_ = 0;
  }
  index_new_nodes();
  v.stats.removed_by_objects = remove_in_zones(now_s, object_list_);
  v.stats.removed_by_sampling = sample_tree(truck.state);

  // 3. Candidates: re-checked from their own start; deleted when infeasible or when the truck
  // is no longer where they start and cannot get there (it stands elsewhere).
  {
    std::vector<OnlineCandidate> kept;
    for (OnlineCandidate& c : candidates_) {
      const Direction d0 = c.plan.maneuvers.front().direction;
      const bool reachable = !standing || near(c.start, truck.state, d0);
      if (reachable && !first_conflict(c.plan, 0, 0, now_s, true)) kept.push_back(std::move(c));
    }
    v.stats.dropped_candidates = static_cast<int>(candidates_.size() - kept.size());
    candidates_ = std::move(kept);
  }

  auto switch_to_candidate = [&](bool rolled_only = false) -> bool {
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      if (rolled_only && !candidates_[i].rolled) continue;
      const Direction d0 = candidates_[i].plan.maneuvers.front().direction;
      if (!near(candidates_[i].start, truck.state, d0)) continue;
      // The candidate was planned to where the truck was going to stand; it stands within the
      // goal tolerance of that. Connect from where it actually stands (4.5), so the follower
      // starts on the path instead of absorbing up to the tolerance.
      if (params_.post_process) {
        bool rolled = false;
        std::optional<Plan> from_here = make_plan(candidates_[i].raw, truck.state, now_s, &rolled);
        if (from_here && (rolled || !candidates_[i].rolled) &&
            !first_conflict(*from_here, 0, 0, now_s, true))
          candidates_[i].plan = std::move(*from_here);
      }
      current_ = std::move(candidates_[i].plan);
      candidates_.clear();  // the rest started from the old trajectory's situation
      cursor_ = {};
      stopped_for_conflict_ = false;
      blocked_since_ = -1.0;
      v.action = OnlineAction::Switched;
      v.reason = OnlineReason::None;
      v.trajectory = current_;
      return true;
    }
    return false;
  };

  if (!current_) {
    // Initialisation (offline CL-RRT): grow with the truck's configuration as the goal; restart
    // the tree when one tree's budget is spent without a solution (Table 6.1).
    search_->set_truck_target(to_trailer_axle(truck.state, vehicle_));
    if (init_iterations_ >= params_.planner.iterations_per_tree && candidates_.empty()) {
      search_->reset_tree();
      cell_nodes_.clear();
      indexed_upto_ = 0;
      init_iterations_ = 0;
    }
    grow(params_.init_iterations_per_update, stop, v.stats);
    // The initial trajectory must be feasible with the objects as well.
    std::vector<OnlineCandidate> kept;
    for (OnlineCandidate& c : candidates_)
      if (!first_conflict(c.plan, 0, 0, now_s, true)) kept.push_back(std::move(c));
    candidates_ = std::move(kept);
    if (init_since_ < 0.0 && !candidates_.empty()) init_since_ = now_s;
    const bool wait_for_rolled = now_s - init_since_ < params_.init_drivable_wait;
    if (!switch_to_candidate(wait_for_rolled)) {
      v.action = OnlineAction::SmoothStop;
      v.reason = OnlineReason::NoTrajectory;
      v.decel = params_.comfort_decel;
    }
    v.stats.alive_nodes = search_->alive_count();
    v.stats.candidates = static_cast<int>(candidates_.size());
    return v;
  }

  // 3. Feasibility of the current trajectory from the truck's progress.
  track(truck);
  const auto conflict =
      first_conflict(*current_, cursor_.maneuver, cursor_.sample, now_s, standing);
  const double v2 = truck.speed * truck.speed;
  const double d_comfort = v2 / (2.0 * params_.comfort_decel);
  TruckAxleState goal = truck.state;  // where new candidates should start

  if (!conflict || !standing) blocked_since_ = -1.0;
  if (!conflict) {
    v.action = OnlineAction::Continue;
    v.reason = stopped_for_conflict_ ? OnlineReason::Resumed : OnlineReason::None;
    stopped_for_conflict_ = false;
    if (!standing) goal = pose_ahead(d_comfort);
  } else {
    stopped_for_conflict_ = true;
    v.conflict_distance = conflict->distance;
    v.conflict_time = conflict->time;
    v.conflict_object = conflict->object;
    if (standing) {
      if (blocked_since_ < 0.0) blocked_since_ = now_s;
      const bool may_switch = now_s - blocked_since_ >= params_.switch_after;
      if (!may_switch || !switch_to_candidate()) {
        v.action = OnlineAction::SmoothStop;
        v.reason = OnlineReason::PredictedCollision;
        v.stop_distance = 0.0;
        v.decel = params_.comfort_decel;
      }
    } else {
      const double room = conflict->distance - params_.stop_margin;
      if (room >= d_comfort) {
        v.action = OnlineAction::SmoothStop;
        v.reason = OnlineReason::PredictedCollision;
        // The truck will stand where it stops: take the first stop point from the comfortable
        // one on that no object is predicted to reach while it stands (an object's lane is no
        // place to wait in), else the comfortable one.
        v.stop_distance = d_comfort;
        for (double d = d_comfort; d <= room + 1e-9; d += params_.check_spacing)
          if (standing_safe(pose_ahead(d), now_s + std::sqrt(2.0 * d / params_.comfort_decel))) {
            v.stop_distance = d;
            break;
          }
        v.decel = std::min(params_.comfort_decel, v2 / (2.0 * std::max(v.stop_distance, 1e-6)));
      } else {
        v.action = OnlineAction::EmergencyStop;
        v.reason = OnlineReason::NoFeasibleTrajectory;
        v.decel = params_.emergency_decel;
        v.stop_distance = v2 / (2.0 * params_.emergency_decel);
      }
      goal = pose_ahead(v.stop_distance);
    }
  }

  // 5. Expansion towards where the truck will stand. While the current trajectory is fine and
  // the store is full, the frame's budget is not spent (the candidates would only go stale).
  const bool needed =
      conflict || standing || static_cast<int>(candidates_.size()) < params_.max_candidates;
  if (v.action != OnlineAction::Switched && needed) {
    search_->set_truck_target(to_trailer_axle(goal, vehicle_));
    grow(params_.iterations_per_update, stop, v.stats);
  }
  v.stats.alive_nodes = search_->alive_count();
  v.stats.candidates = static_cast<int>(candidates_.size());
  return v;
}

}  // namespace dockpilot
