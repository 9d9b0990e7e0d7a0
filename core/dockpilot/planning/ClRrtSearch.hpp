#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/planning/BranchSimulator.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"
#include "dockpilot/planning/NodeGridIndex.hpp"
#include "dockpilot/planning/PortableRandom.hpp"
#include "dockpilot/planning/StopCondition.hpp"

namespace dockpilot {

/// One CL-RRT tree and the steps that grow it (4.3): sampling (4.3.1, Table 4.1, 6.1.2.2), node
/// choice by the L_b / L_p heuristics with the pure-pursuit arc pre-check, closed-loop branch
/// simulation under the branch limits of Table 6.2, goal attempts (Table 6.3) and the path
/// optimisation of Algorithm 3. The tree is rooted at the slot (the slot root) and grows towards
/// the truck target, the truck-trailer's configuration: the thesis's "goal" attempts and goal
/// tolerances are about reaching the truck target. ClRrtPlanner runs the outer loop of Table 6.1
/// over it; OnlineClRrt (4.3.3) keeps one alive while the truck drives, moves its truck target,
/// prunes subtrees and grows it a few iterations per control frame.
///
/// Node ids are stable; removed nodes stay in nodes() with alive = false (their slots are not
/// reused), so callers may keep ids in their own tables. Deterministic for a seed; not
/// thread-safe (one instance per thread).
class ClRrtSearch {
 public:
  /// One simulated branch in tree time (from the slot outwards), with what re-simulating it
  /// needs.
  struct Branch {
    Direction dir = Direction::Forward;
    BranchGuide guide;
    double max_time = 0.0;
    bool to_goal = false;  ///< the goal connection (ends where the guide ends)
    std::vector<TruckAxleState> states;
    std::vector<double> steering;
    double length = 0.0;  ///< [m] truck rear axle arc length
  };
  struct Node {
    TruckAxleState s;
    Point2 trailer;         ///< [m] trailer axle position
    double steering = 0.0;  ///< [rad]
    int parent = -1;
    int branch = -1;        ///< index into branches(): from the parent to this node
    double path_len = 0.0;  ///< [m] truck arc length from the root
    bool alive = true;
    bool indexed = false;  ///< in the nearest-node indexes (goal nodes are not)
    std::vector<int> children;
  };
  /// A path from the slot root to a node that reached the truck target, in tree order.
  struct Solution {
    std::vector<Branch> branches;  ///< branches[0] leaves the slot
    double cost = 0.0;             ///< (4.12)
    std::vector<int> nodes;        ///< node ids along it, root excluded (tree order)
  };

  /// `problem` is copied; `checker` must outlive the search.
  ClRrtSearch(const VehicleParams& vehicle, const ClRrtParams& params, const ClRrtProblem& problem,
              const StateValidityChecker& checker, std::uint64_t seed);

  /// Drops every node but a fresh root at the slot, with the straight root branch of
  /// ClRrtParams::root_straight unless `straight` is false.
  void reset_tree(bool straight = true);
  /// One expansion iteration: sample, choose a node, pre-check, simulate. The new node's id, or
  /// -1 when nothing was added.
  int expand();
  /// Goal attempt (towards the truck target) from `node` in a random direction; a solution found
  /// is appended to solutions(), a failed run may leave a partial branch as a new node.
  void try_goal(int node);

  /// Moves the truck target (the truck-trailer's configuration) and the interim / goal sampling
  /// biases with it. Solutions found so far are kept (they end at the old target).
  void set_truck_target(const TrailerAxleState& target);
  /// Removes `node` and every node below it (Fig. 4.10); the root cannot be removed. Returns the
  /// number of nodes removed.
  int remove_subtree(int node);

  /// Algorithm 3 on a solution: shortcuts tracked in closed loop, kept only when the re-simulated
  /// rest stays valid, reaches the truck target and costs less. At most max_shortcut_attempts
  /// tries, fewer when `stop` fires.
  Solution optimize(Solution sol, const StopCondition& stop);
  /// A solution in driving order (the tree's branches reversed, each driven the other way).
  std::vector<ClRrtManeuver> to_maneuvers(const Solution& sol) const;
  /// (4.12) of tree-order branches ending near the truck target.
  double cost(const std::vector<Branch>& branches) const;

  std::vector<Solution>& solutions() { return found_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Branch>& branches() const { return branches_; }
  int alive_count() const { return alive_; }
  /// The truck target (truck-axle form), where the tree has to arrive.
  const TruckAxleState& truck_target() const { return target_; }
  /// The slot root (truck-axle form), where the tree grows from.
  const TruckAxleState& slot_root() const { return root_; }
  /// The node every expansion hangs from: the end of the straight root branch
  /// (ClRrtParams::root_straight), else the root (0). When the straight branch is removed
  /// (remove_subtree) nothing can grow until reset_tree().
  int base() const { return base_; }
  const ClRrtProblem& problem() const { return problem_; }

  // Effort counters since construction.
  int total_nodes() const { return total_nodes_; }
  int simulations() const { return simulations_; }
  int collision_checks() const { return collision_checks_; }
  int shortcuts() const { return shortcuts_; }

 private:
  Point2 trailer_point(const TruckAxleState& s) const;
  /// guidance_pose(n.s, dir), from the stored trailer axle.
  static Pose2 node_guidance(const Node& n, Direction dir);
  int add_node(const Node& n, bool index);
  int attach(int parent, Branch&& b, bool index);
  void build_sampling_cells();
  bool cell_free(double x, double y) const;
  bool point_free(double x, double y) const;
  bool inside(double x, double y) const;
  void draw_sample(Direction& dir, double& x, double& y);
  /// Pure-pursuit arc pre-check: points every arc_check_step along the arc free in the grid.
  bool arc_free(const Pose2& from, double length, double curvature) const;
  BranchOutcome simulate(const TruckAxleState& s, double steer, Direction dir,
                         const BranchGuide& guide, double max_time, bool ranges);
  std::optional<Branch> connect(const TruckAxleState& s, double steer, Direction dir,
                                const Pose2& target, double radius, bool ranges);
  bool goal_reached(const TruckAxleState& s, Direction dir) const;
  Pose2 target_pose(Direction dir) const { return guidance_pose(target_, vp_, dir); }
  Solution extract(int node) const;
  std::optional<std::vector<Branch>> resimulate(const TruckAxleState& s, double steer,
                                                std::vector<Branch>::const_iterator first,
                                                std::vector<Branch>::const_iterator last);

  ClRrtParams p_;
  VehicleParams vp_;
  ClRrtProblem problem_;
  const StateValidityChecker& checker_;
  BranchSimulator sim_;
  PortableRandom rng_;
  NodeGridIndex idx_fwd_, idx_rev_;
  TruckAxleState target_, root_;
  int base_ = 0;
  Point2 mid_;
  double sx_ = 1.0, sy_ = 1.0, s_len_ = 1.0;
  double kappa_fwd_ = 0.0, kappa_rev_ = 0.0;
  std::vector<Node> nodes_;
  std::vector<Branch> branches_;
  std::vector<std::uint8_t> sample_cells_;  // 1 = coarse cell usable for sampling
  int cells_x_ = 0, cells_y_ = 0;
  std::vector<Solution> found_;
  int simulations_ = 0;
  int collision_checks_ = 0;
  int total_nodes_ = 0;
  int shortcuts_ = 0;
  int alive_ = 0;
  std::vector<std::pair<double, int>> cand_;
};

}  // namespace dockpilot
