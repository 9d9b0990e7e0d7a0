#include "dockpilot/planning/ClRrtSearch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dockpilot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Direction opposite(Direction d) {
  return d == Direction::Forward ? Direction::Reverse : Direction::Forward;
}

// [m] longest guide handed to a branch simulation (see expand()).
constexpr double kMaxGuideLength = 1000.0;

// Length and curvature of the pure-pursuit arc from a pose (yaw = travel direction) through a
// point: kappa = 2 sin(theta) / d, L = d theta / sin(theta) (4.3, the L_b heuristic).
struct Arc {
  double length = kInf;
  double curvature = 0.0;
};
Arc pure_pursuit_arc(const Pose2& from, double px, double py) {
  const double dx = px - from.x, dy = py - from.y;
  const double d = std::hypot(dx, dy);
  Arc a;
  if (d < 1e-9) return {0.0, 0.0};
  const double theta = wrap_angle(std::atan2(dy, dx) - from.yaw);
  const double st = std::sin(theta);
  a.curvature = 2.0 * st / d;
  a.length = std::abs(theta) < 1e-9 ? d : d * theta / st;
  return a;
}

// Limits of Table 6.2 tracked over one branch, plus the swept collision check.
class BranchLimitCheck {
 public:
  BranchLimitCheck(const ClRrtParams& p, const StateValidityChecker& checker, bool ranges,
                   const TruckAxleState& start, Direction dir)
      : p_(p),
        checker_(checker),
        ranges_(ranges),
        max_hitch_(dir == Direction::Forward ? p.max_reverse_driven_hitch : kInf) {
    const double g = hitch_angle(start.beta, start.delta);
    g_min_ = g_max_ = g;
    b_min_ = b_max_ = start.beta;
  }
  bool operator()(const TruckAxleState& a, const TruckAxleState& b) {
    const double g = hitch_angle(b.beta, b.delta);
    if (std::abs(g) > max_hitch_) return false;
    g_min_ = std::min(g_min_, g);
    g_max_ = std::max(g_max_, g);
    b_min_ = std::min(b_min_, b.beta);
    b_max_ = std::max(b_max_, b.beta);
    sum_db_ += std::abs(b.beta - a.beta);
    sum_dd_ += std::abs(wrap_angle(b.delta - a.delta));
    if (sum_db_ > p_.max_sum_dbeta || sum_dd_ > p_.max_sum_ddelta) return false;
    if (ranges_ && (g_max_ - g_min_ > p_.max_gamma_range || b_max_ - b_min_ > p_.max_beta_range))
      return false;
    ++checks;
    return checker_.is_motion_valid(a, 0.0, b, 0.0);
  }
  int checks = 0;

 private:
  const ClRrtParams& p_;
  const StateValidityChecker& checker_;
  bool ranges_;
  double max_hitch_;
  double g_min_, g_max_, b_min_, b_max_;
  double sum_db_ = 0.0, sum_dd_ = 0.0;
};

}  // namespace

ClRrtSearch::ClRrtSearch(const VehicleParams& vehicle, const ClRrtParams& params,
                         const ClRrtProblem& problem, const StateValidityChecker& checker,
                         std::uint64_t seed)
    : p_(params),
      vp_(vehicle),
      problem_(problem),
      checker_(checker),
      sim_(vehicle, params.simulation),
      rng_(seed),
      idx_fwd_(params.index_cell),
      idx_rev_(params.index_cell) {
  root_ = to_truck_axle(problem.slot_root, vp_);
  const Workspace& w = problem.workspace;
  mid_ = {0.5 * (w.x_min + w.x_max), 0.5 * (w.y_min + w.y_max)};
  sx_ = std::max(1e-3, (w.x_max - w.x_min) / p_.reference_extent_x);
  sy_ = std::max(1e-3, (w.y_max - w.y_min) / p_.reference_extent_y);
  s_len_ = std::sqrt(sx_ * sy_);
  kappa_fwd_ = 0.9 * vp_.max_curvature();
  const double g = p_.simulation.max_hitch_reference;
  kappa_rev_ = std::sin(g) / (vp_.L1 - vp_.H * std::cos(g));
  set_truck_target(problem.truck_target);
  build_sampling_cells();
}

void ClRrtSearch::set_truck_target(const TrailerAxleState& target) {
  problem_.truck_target = target;
  target_ = to_truck_axle(target, vp_);
}

void ClRrtSearch::reset_tree(bool with_straight) {
  nodes_.clear();
  branches_.clear();
  idx_fwd_.clear();
  idx_rev_.clear();
  alive_ = 0;
  base_ = 0;
  Node r;
  r.s = root_;
  r.trailer = trailer_point(root_);
  // With a straight root branch the slot node itself is not offered to the expansion.
  Branch straight;
  straight.dir = Direction::Forward;
  const double ds = p_.simulation.speed_forward * p_.simulation.dt_forward;
  const int steps = with_straight ? static_cast<int>(std::floor(p_.root_straight / ds + 1e-9)) : 0;
  straight.states.push_back(root_);
  straight.steering.push_back(0.0);
  for (int i = 1; i <= steps; ++i) {
    TruckAxleState s = root_;
    s.x += i * ds * std::cos(root_.beta);
    s.y += i * ds * std::sin(root_.beta);
    ++collision_checks_;
    if (!checker_.is_valid(s)) break;
    straight.states.push_back(s);
    straight.steering.push_back(0.0);
    straight.length = i * ds;
  }
  const bool use_straight = straight.states.size() >= 2 && straight.length >= p_.min_branch_length;
  add_node(r, !use_straight);
  if (!use_straight) return;
  straight.max_time = static_cast<double>(straight.states.size() - 1) * p_.simulation.dt_forward;
  straight.guide.start = {root_.x, root_.y, root_.beta};
  straight.guide.pieces = {{0.0, straight.length}};
  straight.guide.extension = 0.0;
  base_ = attach(0, std::move(straight), true);
}

Pose2 ClRrtSearch::node_guidance(const Node& n, Direction dir) {
  // guidance_pose from the stored trailer axle: the same value without recomputing it per
  // candidate (the nearest-node query scores every node of the neighbouring cells).
  if (dir == Direction::Forward) return {n.s.x, n.s.y, n.s.beta};
  return {n.trailer.x, n.trailer.y, wrap_angle(n.s.delta + std::numbers::pi)};
}

Point2 ClRrtSearch::trailer_point(const TruckAxleState& s) const {
  const TrailerAxleState t = to_trailer_axle(s, vp_);
  return {t.x, t.y};
}

bool ClRrtSearch::inside(double x, double y) const {
  const Workspace& w = problem_.workspace;
  return x >= w.x_min && x <= w.x_max && y >= w.y_min && y <= w.y_max;
}

int ClRrtSearch::add_node(const Node& n, bool index) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(n);
  nodes_.back().indexed = index;
  nodes_.back().alive = true;
  if (index) {
    idx_fwd_.insert(id, n.s.x, n.s.y);
    idx_rev_.insert(id, n.trailer.x, n.trailer.y);
  }
  if (n.parent >= 0) nodes_[static_cast<std::size_t>(n.parent)].children.push_back(id);
  ++total_nodes_;
  ++alive_;
  return id;
}

int ClRrtSearch::attach(int parent, Branch&& b, bool index) {
  Node n;
  n.s = b.states.back();
  n.trailer = trailer_point(n.s);
  n.steering = b.steering.back();
  n.parent = parent;
  n.branch = static_cast<int>(branches_.size());
  n.path_len = nodes_[static_cast<std::size_t>(parent)].path_len + b.length;
  branches_.push_back(std::move(b));
  return add_node(n, index);
}

int ClRrtSearch::remove_subtree(int node) {
  if (node <= 0 || node >= static_cast<int>(nodes_.size()) ||
      !nodes_[static_cast<std::size_t>(node)].alive)
    return 0;
  // Detach from the parent, then walk the subtree with an explicit stack (deep trees).
  Node& top = nodes_[static_cast<std::size_t>(node)];
  auto& siblings = nodes_[static_cast<std::size_t>(top.parent)].children;
  siblings.erase(std::remove(siblings.begin(), siblings.end(), node), siblings.end());
  int removed = 0;
  std::vector<int> stack{node};
  while (!stack.empty()) {
    const int id = stack.back();
    stack.pop_back();
    Node& n = nodes_[static_cast<std::size_t>(id)];
    if (!n.alive) continue;
    n.alive = false;
    if (n.indexed) {
      idx_fwd_.erase(id, n.s.x, n.s.y);
      idx_rev_.erase(id, n.trailer.x, n.trailer.y);
    }
    for (int c : n.children) stack.push_back(c);
    n.children.clear();
    if (n.branch >= 0) {
      // The branch is unreachable now: free its samples (the slot keeps ids stable).
      Branch& b = branches_[static_cast<std::size_t>(n.branch)];
      std::vector<TruckAxleState>().swap(b.states);
      std::vector<double>().swap(b.steering);
    }
    ++removed;
    --alive_;
  }
  return removed;
}

std::vector<ClRrtManeuver> ClRrtSearch::to_maneuvers(const Solution& sol) const {
  // Driving order: the tree's branches reversed, each driven in the opposite direction. The
  // model (3.1) is driftless (rates proportional to v), so the reversed run retraces the same
  // poses exactly with the steering applied in reverse order.
  std::vector<ClRrtManeuver> out;
  for (auto it = sol.branches.rbegin(); it != sol.branches.rend(); ++it) {
    const Direction d = opposite(it->dir);
    const std::size_t n = it->states.size();
    if (n == 0) continue;
    if (out.empty() || out.back().direction != d) {
      ClRrtManeuver m;
      m.direction = d;
      m.states.push_back(it->states[n - 1]);
      m.steering.push_back(it->steering[n - 1]);
      out.push_back(std::move(m));
    }
    ClRrtManeuver& m = out.back();
    for (std::size_t j = 1; j < n; ++j) {
      m.states.push_back(it->states[n - 1 - j]);
      m.steering.push_back(it->steering[n - j]);
    }
  }
  return out;
}

void ClRrtSearch::build_sampling_cells() {
  const OccupancyGrid* g = problem_.grid;
  if (g == nullptr || g->width <= 0 || g->height <= 0) return;
  const Workspace& w = problem_.workspace;
  cells_x_ = std::max(1, static_cast<int>(std::ceil((w.x_max - w.x_min) / p_.sample_cell)));
  cells_y_ = std::max(1, static_cast<int>(std::ceil((w.y_max - w.y_min) / p_.sample_cell)));
  std::vector<int> occ(static_cast<std::size_t>(cells_x_) * cells_y_, 0);
  std::vector<int> tot(occ.size(), 0);
  // One pass over the grid cells inside the workspace window (6.1.2.2: the window of the map
  // that the workspace covers is the occupancy map of the problem).
  const int c0 = std::max(0, static_cast<int>(std::floor((w.x_min - g->origin_x) / g->resolution)));
  const int c1 =
      std::min(g->width, static_cast<int>(std::ceil((w.x_max - g->origin_x) / g->resolution)));
  const int r0 = std::max(0, static_cast<int>(std::floor((w.y_min - g->origin_y) / g->resolution)));
  const int r1 =
      std::min(g->height, static_cast<int>(std::ceil((w.y_max - g->origin_y) / g->resolution)));
  for (int r = r0; r < r1; ++r) {
    const double y = g->origin_y + (r + 0.5) * g->resolution;
    const int cy = std::clamp(static_cast<int>((y - w.y_min) / p_.sample_cell), 0, cells_y_ - 1);
    for (int c = c0; c < c1; ++c) {
      const double x = g->origin_x + (c + 0.5) * g->resolution;
      const int cx = std::clamp(static_cast<int>((x - w.x_min) / p_.sample_cell), 0, cells_x_ - 1);
      const std::size_t k = static_cast<std::size_t>(cy) * cells_x_ + cx;
      ++tot[k];
      if (g->occupied(c, r)) ++occ[k];
    }
  }
  sample_cells_.assign(occ.size(), 1);
  // A coarse cell is feasible for sampling when at most half of it is occupied.
  for (std::size_t k = 0; k < occ.size(); ++k) sample_cells_[k] = 2 * occ[k] <= tot[k] ? 1 : 0;
}

bool ClRrtSearch::cell_free(double x, double y) const {
  if (sample_cells_.empty()) return true;
  const Workspace& w = problem_.workspace;
  const int cx = std::clamp(static_cast<int>((x - w.x_min) / p_.sample_cell), 0, cells_x_ - 1);
  const int cy = std::clamp(static_cast<int>((y - w.y_min) / p_.sample_cell), 0, cells_y_ - 1);
  return sample_cells_[static_cast<std::size_t>(cy) * cells_x_ + cx] != 0;
}

bool ClRrtSearch::point_free(double x, double y) const {
  if (!inside(x, y)) return false;
  const OccupancyGrid* g = problem_.grid;
  if (g == nullptr || g->width <= 0) return true;
  const int c = static_cast<int>(std::floor((x - g->origin_x) / g->resolution));
  const int r = static_cast<int>(std::floor((y - g->origin_y) / g->resolution));
  if (c < 0 || r < 0 || c >= g->width || r >= g->height) return true;  // off the map: unknown
  return !g->occupied(c, r);
}

void ClRrtSearch::draw_sample(Direction& dir, double& x, double& y) {
  // Table 4.1 rows: {forward mid, forward (mid + P_m)/2, reverse mid, reverse (mid + P_f)/2}.
  double probability[4] = {p_.p_forward_mid, p_.p_forward_interim, p_.p_reverse_mid,
                           p_.p_reverse_goal};
  if (p_.sampling == ClRrtSampling::Maze) probability[1] = 0.0;
  if (p_.sampling == ClRrtSampling::MidpointOnly) {
    probability[0] += probability[1];
    probability[1] = 0.0;
    probability[2] += probability[3];
    probability[3] = 0.0;
  }
  const double total = probability[0] + probability[1] + probability[2] + probability[3];
  const double u = rng_.uniform() * total;
  int row = 0;
  for (double acc = probability[0]; row < 3 && u >= acc; acc += probability[++row]) {
  }
  dir = row < 2 ? Direction::Forward : Direction::Reverse;
  // Centre and standard deviations [m] of the row's normal law (reference field, scaled below).
  double centre_x = mid_.x, centre_y = mid_.y;
  double sigma_x = p_.sigma_x_forward_mid, sigma_y = p_.sigma_y_forward_mid;
  const TrailerAxleState& slot = problem_.slot_root;      // P_s
  const TrailerAxleState& truck = problem_.truck_target;  // P_f
  if (row == 1) {
    // Interim point P_m: L_m along the line from the slot P_s towards the truck P_f.
    const double lm = rng_.uniform(p_.lm_min, p_.lm_max);
    const double dx = truck.x - slot.x, dy = truck.y - slot.y;
    const double d = std::max(1e-9, std::hypot(dx, dy));
    const double pmx = slot.x + lm * s_len_ * dx / d, pmy = slot.y + lm * s_len_ * dy / d;
    centre_x = 0.5 * (mid_.x + pmx);
    centre_y = 0.5 * (mid_.y + pmy);
    sigma_x = std::max(p_.sigma_interim_min,
                       p_.sigma_x_forward_interim - p_.sigma_x_interim_slope * lm);
    sigma_y = std::max(p_.sigma_interim_min,
                       p_.sigma_y_forward_interim - p_.sigma_y_interim_slope * lm);
  } else if (row == 2) {
    sigma_x = p_.sigma_x_reverse_mid;
    sigma_y = p_.sigma_y_reverse_mid;
  } else if (row == 3) {
    centre_x = 0.5 * (mid_.x + truck.x);
    centre_y = 0.5 * (mid_.y + truck.y);
    sigma_x = p_.sigma_x_reverse_goal;
    sigma_y = p_.sigma_y_reverse_goal;
  }
  sigma_x *= sx_;
  sigma_y *= sy_;
  const Workspace& w = problem_.workspace;
  for (int t = 0; t < p_.sample_tries; ++t) {
    x = rng_.normal(centre_x, sigma_x);
    y = rng_.normal(centre_y, sigma_y);
    if (!inside(x, y) || !cell_free(x, y)) continue;
    if (!sample_cells_.empty()) {
      // 6.1.2.2: the sample is drawn inside the feasible square cell with a normal law.
      const double c = p_.sample_cell;
      const double cx = w.x_min + (std::floor((x - w.x_min) / c) + 0.5) * c;
      const double cy = w.y_min + (std::floor((y - w.y_min) / c) + 0.5) * c;
      x = std::clamp(rng_.normal(cx, 0.25 * c), cx - 0.5 * c, cx + 0.5 * c);
      y = std::clamp(rng_.normal(cy, 0.25 * c), cy - 0.5 * c, cy + 0.5 * c);
      x = std::clamp(x, w.x_min, w.x_max);
      y = std::clamp(y, w.y_min, w.y_max);
    }
    return;
  }
  x = std::clamp(x, w.x_min, w.x_max);
  y = std::clamp(y, w.y_min, w.y_max);
}

BranchOutcome ClRrtSearch::simulate(const TruckAxleState& s, double steer, Direction dir,
                                    const BranchGuide& guide, double max_time, bool ranges) {
  BranchLimitCheck check(p_, checker_, ranges, s, dir);
  ++simulations_;
  BranchOutcome o = sim_.simulate(
      s, steer, dir, guide, max_time,
      [&check](const TruckAxleState& a, const TruckAxleState& b) { return check(a, b); });
  collision_checks_ += check.checks;
  return o;
}

bool ClRrtSearch::arc_free(const Pose2& from, double length, double curvature) const {
  const double len = std::min(length, p_.max_branch_length);
  const int n = std::max(1, static_cast<int>(std::ceil(len / p_.arc_check_step)));
  for (int i = 1; i <= n; ++i) {
    const double s = len * i / n;
    const double dh = curvature * s;
    const double half = 0.5 * dh;
    const double sinc = std::abs(half) < 1e-9 ? 1.0 : std::sin(half) / half;
    const double x = from.x + s * sinc * std::cos(from.yaw + half);
    const double y = from.y + s * sinc * std::sin(from.yaw + half);
    if (!point_free(x, y)) return false;
  }
  return true;
}

int ClRrtSearch::expand() {
  Direction dir;
  double sx, sy;
  draw_sample(dir, sx, sy);
  const bool use_lp = !rng_.bernoulli(p_.mu_b);
  const double kappa_max = dir == Direction::Forward ? kappa_fwd_ : kappa_rev_;
  auto score = [&](int id, double cutoff) {
    const Node& n = nodes_[id];
    const Pose2 g = node_guidance(n, dir);
    // The arc is never shorter than the chord: a node whose chord (with a rounding margin)
    // already exceeds the k-th best score cannot enter the candidates.
    const double cx = sx - g.x, cy = sy - g.y;
    const double chord = std::sqrt(cx * cx + cy * cy) * (1.0 - 1e-9);
    if (chord + (use_lp ? n.path_len : 0.0) > cutoff) return kInf;
    const Arc a = pure_pursuit_arc(g, sx, sy);
    if (std::abs(a.curvature) > kappa_max) return kInf;
    return use_lp ? a.length + n.path_len : a.length;
  };
  NodeGridIndex& idx = dir == Direction::Forward ? idx_fwd_ : idx_rev_;
  idx.best(sx, sy, p_.node_candidates, std::function<double(int, double)>(score), cand_);
  for (const auto& [sc, id] : cand_) {
    const Node& n = nodes_[id];
    const Pose2 from = node_guidance(n, dir);
    const Arc a = pure_pursuit_arc(from, sx, sy);
    if (!arc_free(from, a.length, a.curvature))
      continue;  // cheap pre-check failed: next lowest-cost node
    const double len = std::min(a.length, p_.max_branch_length);
    const double t = rng_.uniform(p_.min_sim_fraction, 1.0) * len / std::abs(sim_.speed(dir));
    Branch b;
    b.dir = dir;
    b.guide.start = from;
    // The arc to a sample nearly behind the node is almost a full circle of tiny curvature,
    // d theta / sin(theta) long: up to hundreds of kilometres, sampled every 0.25 m into one
    // polyline of tens of MB per branch (daemon RSS peaks of 240 MiB in the soak test). A
    // branch drives at most max_branch_length of it; the cut keeps every guide shorter than
    // 1 km as it was.
    b.guide.pieces = {{a.curvature, std::min(a.length, kMaxGuideLength)}};
    b.max_time = t;
    BranchOutcome o = simulate(n.s, n.steering, dir, b.guide, t, true);
    if (o.end == BranchOutcome::End::Rejected || o.end == BranchOutcome::End::Jackknife ||
        o.length < p_.min_branch_length)
      return -1;
    b.states = std::move(o.states);
    b.steering = std::move(o.steering);
    b.length = o.length;
    return attach(id, std::move(b), true);
  }
  return -1;
}

std::optional<ClRrtSearch::Branch> ClRrtSearch::connect(const TruckAxleState& s, double steer,
                                                        Direction dir, const Pose2& target,
                                                        double radius, bool ranges) {
  const Pose2 from = guidance_pose(s, vp_, dir);
  const auto dub = DubinsPath::shortest(from, target, radius);
  if (!dub || dub->length() > p_.max_goal_connection) return std::nullopt;
  Branch b;
  b.dir = dir;
  b.to_goal = true;
  b.guide.start = from;
  b.guide.pieces.assign(dub->pieces.begin(), dub->pieces.end());
  b.max_time = 1.5 * dub->length() / std::abs(sim_.speed(dir)) + 3.0;
  BranchOutcome o = simulate(s, steer, dir, b.guide, b.max_time, ranges);
  const bool completed = o.end == BranchOutcome::End::Completed;
  b.states = std::move(o.states);
  b.steering = std::move(o.steering);
  b.length = o.length;
  if (!completed) {
    // Keep the valid first part for the caller, marked as not reaching the target.
    b.to_goal = false;
  }
  return b;
}

bool ClRrtSearch::goal_reached(const TruckAxleState& s, Direction dir) const {
  const ClRrtGoalTolerance& tol = dir == Direction::Forward ? p_.goal_forward : p_.goal_reverse;
  const Pose2 target = target_pose(dir);
  const Pose2 reached = guidance_pose(s, vp_, dir);
  return std::hypot(reached.x - target.x, reached.y - target.y) <= tol.distance &&
         std::abs(wrap_angle(s.beta - target_.beta)) <= tol.beta &&
         std::abs(wrap_angle(s.delta - target_.delta)) <= tol.delta;
}

void ClRrtSearch::try_goal(int node) {
  if (node < 0 || node >= static_cast<int>(nodes_.size()) ||
      !nodes_[static_cast<std::size_t>(node)].alive)
    return;
  const Direction dir = rng_.bernoulli(p_.p_goal_forward) ? Direction::Forward : Direction::Reverse;
  const Node n = nodes_[static_cast<std::size_t>(node)];
  const double radius = dir == Direction::Forward ? p_.goal_radius_forward : p_.goal_radius_reverse;
  const Pose2 target = target_pose(dir);
  const Pose2 from = guidance_pose(n.s, vp_, dir);
  if (std::hypot(target.x - from.x, target.y - from.y) > p_.max_goal_connection) return;
  auto b = connect(n.s, n.steering, dir, target, radius, false);
  if (!b) return;
  if (b->to_goal && goal_reached(b->states.back(), dir)) {
    const int id = attach(node, std::move(*b), false);
    found_.push_back(extract(id));
    return;
  }
  // Not reached: a shorter first part of the run becomes a new node (4.3), if long enough.
  const std::size_t keep = static_cast<std::size_t>(
      std::floor(static_cast<double>(b->states.size() - 1) * p_.partial_goal_fraction));
  if (keep < 1) return;
  Branch part;
  part.dir = dir;
  part.guide = b->guide;
  part.max_time = static_cast<double>(keep) *
                  (dir == Direction::Forward ? p_.simulation.dt_forward : p_.simulation.dt_reverse);
  part.states.assign(b->states.begin(), b->states.begin() + static_cast<long>(keep) + 1);
  part.steering.assign(b->steering.begin(), b->steering.begin() + static_cast<long>(keep) + 1);
  part.length = b->length * static_cast<double>(keep) / static_cast<double>(b->states.size() - 1);
  if (part.length < p_.min_branch_length) return;
  attach(node, std::move(part), true);
}

ClRrtSearch::Solution ClRrtSearch::extract(int node) const {
  Solution s;
  for (int id = node; nodes_[static_cast<std::size_t>(id)].parent >= 0;
       id = nodes_[static_cast<std::size_t>(id)].parent) {
    s.branches.push_back(
        branches_[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(id)].branch)]);
    s.nodes.push_back(id);
  }
  std::reverse(s.branches.begin(), s.branches.end());
  std::reverse(s.nodes.begin(), s.nodes.end());
  s.cost = cost(s.branches);
  return s;
}

double ClRrtSearch::cost(const std::vector<Branch>& bs) const {
  // (4.12) with reverse metres weighted 1 + k_rev: path length + k_ang (|beta_N - beta_f| + |delta_N - delta_f|) + k_c n_c. The path
  // ends (in tree time) at the truck's configuration, so the angular terms are the residual
  // errors left to the steering connection.
  double len = 0.0;
  int changes = 0;
  for (std::size_t i = 0; i < bs.size(); ++i) {
    // Forward in tree time is reverse driving of the truck (the tree grows from the slot).
    len += bs[i].length * (bs[i].dir == Direction::Forward ? 1.0 + p_.k_rev : 1.0);
    if (i > 0 && bs[i].dir != bs[i - 1].dir) ++changes;
  }
  if (bs.empty()) return kInf;
  const TruckAxleState& e = bs.back().states.back();
  return len +
         p_.k_ang * (std::abs(wrap_angle(e.beta - target_.beta)) +
                     std::abs(wrap_angle(e.delta - target_.delta))) +
         p_.k_c * changes;
}

std::optional<std::vector<ClRrtSearch::Branch>> ClRrtSearch::resimulate(
    const TruckAxleState& s0, double steer0, std::vector<Branch>::const_iterator first,
    std::vector<Branch>::const_iterator last) {
  std::vector<Branch> out;
  TruckAxleState s = s0;
  double steer = steer0;
  for (auto it = first; it != last; ++it) {
    Branch b = *it;
    BranchOutcome o = simulate(s, steer, b.dir, b.guide, b.max_time, !b.to_goal);
    if (o.end == BranchOutcome::End::Rejected || o.end == BranchOutcome::End::Jackknife)
      return std::nullopt;
    if (b.to_goal &&
        (o.end != BranchOutcome::End::Completed || !goal_reached(o.states.back(), b.dir)))
      return std::nullopt;
    if (o.states.size() < 2) return std::nullopt;
    b.states = std::move(o.states);
    b.steering = std::move(o.steering);
    b.length = o.length;
    s = b.states.back();
    steer = b.steering.back();
    out.push_back(std::move(b));
  }
  return out;
}

ClRrtSearch::Solution ClRrtSearch::optimize(Solution sol, const StopCondition& stop) {
  // Algorithm 3 over the nodes n_0 (slot root) ... n_m (truck target) of the solution; branch i
  // joins n_i and
  // n_{i+1}. A shortcut n_c -> n_t is a Dubins guide for the guidance point, tracked in closed
  // loop; the truck-trailer is then re-simulated along every later branch from where it landed,
  // and the shortcut is kept only if all of that is collision-free, within the limits, still
  // reaches the goal tolerance, and costs less.
  int attempts = 0;
  // The straight root branch stays: shortcuts start at its end.
  std::size_t cur = base_ > 0 ? 1 : 0;
  while (sol.branches.size() >= 2 && cur + 1 < sol.branches.size()) {
    const std::size_t m = sol.branches.size();  // nodes 0..m
    for (std::size_t tgt = m - 1; tgt > cur + 1; --tgt) {
      if (attempts >= p_.max_shortcut_attempts || stop.stop_requested()) return sol;
      ++attempts;
      // Shortcut from node n_c (cur) to node n_t (tgt).
      const TruckAxleState& from = cur == 0 ? root_ : sol.branches[cur - 1].states.back();
      const double from_steer = cur == 0 ? 0.0 : sol.branches[cur - 1].steering.back();
      const TruckAxleState& to = sol.branches[tgt - 1].states.back();
      // Drive in the direction in which the target lies ahead of the guidance point.
      const double ahead =
          (to.x - from.x) * std::cos(from.beta) + (to.y - from.y) * std::sin(from.beta);
      const Direction dir = ahead >= 0.0 ? Direction::Forward : Direction::Reverse;
      const double radius =
          dir == Direction::Forward ? p_.goal_radius_forward : p_.goal_radius_reverse;
      auto b = connect(from, from_steer, dir, guidance_pose(to, vp_, dir), radius, false);
      if (!b || !b->to_goal) continue;
      const TruckAxleState& end = b->states.back();
      const Pose2 landed = guidance_pose(end, vp_, dir), wanted = guidance_pose(to, vp_, dir);
      if (std::hypot(landed.x - wanted.x, landed.y - wanted.y) > p_.shortcut_tolerance ||
          std::abs(wrap_angle(end.beta - to.beta)) > p_.shortcut_tolerance ||
          std::abs(wrap_angle(end.delta - to.delta)) > p_.shortcut_tolerance)
        continue;
      b->to_goal = false;
      b->max_time = b->states.size() > 1
                        ? static_cast<double>(b->states.size() - 1) *
                              (dir == Direction::Forward ? p_.simulation.dt_forward
                                                         : p_.simulation.dt_reverse)
                        : 0.0;
      auto rest = resimulate(b->states.back(), b->steering.back(),
                             sol.branches.begin() + static_cast<long>(tgt), sol.branches.end());
      if (!rest) continue;
      std::vector<Branch> nb(sol.branches.begin(), sol.branches.begin() + static_cast<long>(cur));
      nb.push_back(std::move(*b));
      for (Branch& r : *rest) nb.push_back(std::move(r));
      const double c = cost(nb);
      if (c < sol.cost) {
        sol.branches = std::move(nb);
        sol.cost = c;
        ++shortcuts_;
        break;
      }
    }
    ++cur;
  }
  return sol;
}

}  // namespace dockpilot
