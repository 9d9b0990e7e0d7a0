#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/planning/BranchSimulator.hpp"
#include "dockpilot/planning/StopCondition.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Goal requirements of one reaching direction (Table 6.3): the tree grows from the slot root, and
/// its goal is the truck target, the truck-trailer's current configuration.
struct ClRrtGoalTolerance {
  double distance = 0.4;  ///< [m] position error of the guidance point (eps_d)
  double beta = 0.15;     ///< [rad] truck yaw error (eps_beta)
  double delta = 0.20;    ///< [rad] trailer yaw error (eps_delta)
};

/// How samples are drawn (4.3.1).
enum class ClRrtSampling {
  Standard,      ///< the four biases of Table 4.1 (midpoint, interim point P_m, goal)
  Maze,          ///< 6.1.2.3: no interim-point bias (its probability goes to the others)
  MidpointOnly,  ///< the comparison of Fig. 6.15: normal sampling around the midpoint only
};

/// CL-RRT parameters. Defaults: Tables 4.1, 6.1, 6.2 and 6.3, with the thesis's time budgets
/// (MATLAB, seconds) replaced by iteration budgets, because core reads no clock; the caller
/// bounds wall time with the StopCondition of solve().
struct ClRrtParams {
  // --- outer loop (Table 6.1) ---
  int iterations_per_tree = 1500;       ///< T_max as expansion iterations of one tree
  int max_trees = 5;                    ///< Iter_max: restarts while no solution is found
  int enough_solutions = 6;             ///< Sol_max
  double solved_budget_fraction = 0.5;  ///< TS_max / T_max (6 s / 12 s): budget once solved

  // --- node choice and branch limits (Table 6.2) ---
  double mu_b = 0.96;             ///< probability of the L_b heuristic (else L_p, mu_p = 1 - mu_b)
  int node_candidates = 6;        ///< lowest-cost nodes tried in turn by the arc pre-check
  double max_gamma_range = 0.79;  ///< [rad] range of the hitch angle within one branch
  double max_beta_range = 0.68;   ///< [rad] range of the truck yaw within one branch
  double max_sum_dbeta = 7.54;    ///< [rad] summed |delta beta| within one branch
  double max_sum_ddelta = 7.54;   ///< [rad] summed |delta delta| within one branch

  // --- goal (Table 6.3) ---
  ClRrtGoalTolerance goal_forward{0.4, 0.15, 0.20};
  ClRrtGoalTolerance goal_reverse{0.6, 0.30, 0.40};
  double p_goal_forward = 0.5;         ///< goal attempts: probability of the forward direction
  double goal_radius_forward = 12.0;   ///< [m] Dubins radius of the truck-axle goal guide
  double goal_radius_reverse = 15.0;   ///< [m] Dubins radius of the trailer-axle goal guide
  double max_goal_connection = 60.0;   ///< [m] longest goal guide attempted
  double partial_goal_fraction = 0.5;  ///< share of a failed goal run kept as a new node

  // --- cost (4.12) ---
  double k_ang = 10.0;  ///< [m/rad] weight of the final yaw errors
  double k_c = 5.0;     ///< [m] weight of one direction change
  /// [-] extra weight of every metre the truck drives in reverse, on top of its length: a
  /// driver takes a forward approach and a short reverse over a long reverse across the yard.
  /// 1 = a reverse metre costs two forward ones, the ratio of the cruise speeds of 6.3 (2.78 /
  /// 1.39 m/s), so the cost is proportional to driving time; reverse is also where the trailer's
  /// lateral error builds up. 0 = (4.12) of the thesis. Not in the thesis.
  double k_rev = 1.0;

  // --- sampling (Table 4.1, scaled to the workspace) ---
  // Four biases, each a probability and the standard deviations [m] of its normal law on the
  // reference field (scaled by workspace extent / reference extent, see below). The tree's
  // forward branches are driven in reverse and its reverse branches forward.
  ClRrtSampling sampling = ClRrtSampling::Standard;
  /// Forward branch towards a sample around the workspace midpoint.
  double p_forward_mid = 0.28;
  double sigma_x_forward_mid = 67.4;  ///< [m]
  double sigma_y_forward_mid = 14.7;  ///< [m]
  /// Forward branch towards a sample around the middle of the workspace midpoint and the
  /// interim point P_m (L_m from the slot root towards the truck target). The sigmas shrink as
  /// L_m grows: sigma = max(sigma_min, sigma_interim - slope * L_m), L_m in reference metres.
  double p_forward_interim = 0.52;
  double sigma_x_forward_interim = 33.7;  ///< [m] at L_m = 0
  double sigma_y_forward_interim = 14.7;  ///< [m] at L_m = 0
  double sigma_x_interim_slope = 0.8;     ///< [m/m] decrease of sigma_x per metre of L_m
  double sigma_y_interim_slope = 0.2;     ///< [m/m] decrease of sigma_y per metre of L_m
  double sigma_interim_min = 1.0;         ///< [m] lower bound of both interim sigmas
  /// Reverse branch towards a sample around the workspace midpoint.
  double p_reverse_mid = 0.15;
  double sigma_x_reverse_mid = 44.5;  ///< [m]
  double sigma_y_reverse_mid = 14.7;  ///< [m]
  /// Reverse branch towards a sample around the middle of the workspace midpoint and the truck
  /// target P_f.
  double p_reverse_goal = 0.05;
  double sigma_x_reverse_goal = 35.6;  ///< [m]
  double sigma_y_reverse_goal = 11.8;  ///< [m]
  /// Size of the thesis's test field that the sigmas of Table 4.1 were tuned for [m]; sigmas are
  /// scaled by workspace extent / reference extent (parameters.md).
  double reference_extent_x = 135.0;
  double reference_extent_y = 30.0;
  double lm_min = 8.0;       ///< [m] lower bound of L_m (reference field; scaled like sigma_x)
  double lm_max = 30.0;      ///< [m] upper bound of L_m
  double sample_cell = 4.0;  ///< [m] cell of the occupancy-map sampling (6.1.2.2)
  int sample_tries = 20;     ///< redraws when a sample falls in an occupied or outside cell

  // --- expansion ---
  double min_sim_fraction = 0.3;    ///< simulated time is uniform in [f, 1] x time to the sample
  double max_branch_length = 25.0;  ///< [m] branches never run longer
  double min_branch_length = 1.0;   ///< [m] shorter runs are not added
  double arc_check_step = 1.0;      ///< [m] spacing of the pure-pursuit arc pre-check
  double index_cell = 4.0;          ///< [m] cell of the nearest-node hash
  /// [m] the tree's first branch runs straight out of the slot along its axis (cut short where
  /// it would collide) and every other branch grows from its end, so every plan ends with this
  /// much straight reverse travel into the slot, hitch angle zero. Without it the last metres
  /// are the forward controller's first steering from the slot driven backwards: the hitch
  /// angle falls from ~0.3 rad to 0 within 3 m, which the reverse controller on the lagged
  /// plant cannot follow (final truck-yaw errors of 10-15 deg in the dynamic suite).
  /// [0 = off, the thesis's tree; OnlineClRrt's default 20 m]
  double root_straight = 0.0;
  /// [rad] largest |hitch angle| on the branches the truck will drive in reverse (the tree's
  /// forward branches). The reverse pure pursuit cuts the trailer path's curves by about
  /// L_d^2 K / 2, so sharp reverse curves become lateral errors of 0.5 m on the lagged plant.
  /// [infinity = only gamma_max, the thesis's tree; OnlineClRrt's default 0.22]
  double max_reverse_driven_hitch = std::numeric_limits<double>::infinity();

  // --- path optimisation (Algorithm 3) ---
  bool optimize = true;
  /// Further solutions of the tree offered to solve()'s `accept` predicate, cheapest first and
  /// each optimised in turn, when it rejects the best one: one optimisation and the caller's
  /// check cost a fraction of growing another tree. [0 = the best only, the thesis]
  int max_alternatives = 0;
  int max_shortcut_attempts = 40;
  double shortcut_tolerance = 0.25;  ///< [m] / [rad] how close a shortcut must land on its target

  BranchSimulatorParams simulation;
};

/// A planning request in the frame of the scene. The tree grows from the slot root towards the
/// truck target; the plan drives the other way, from the truck target into the slot.
struct ClRrtProblem {
  TrailerAxleState truck_target;  ///< the truck-trailer's current configuration: where the
                                  ///< tree has to arrive, where the plan starts
  TrailerAxleState slot_root;     ///< final configuration in the slot: the tree's root, where
                                  ///< the plan ends
  Workspace workspace;     ///< sampling bounds
  /// Occupancy map for the cell-based sampling and the arc pre-check; may be null. Collision
  /// checking of the vehicle goes through the StateValidityChecker only.
  const OccupancyGrid* grid = nullptr;
};

/// Builds the problem of a scene: truck target = scenario.initial, slot root = the target slot's
/// pose (trailer axle, beta = delta = slot yaw). Throws std::invalid_argument for an unknown slot.
ClRrtProblem make_clrrt_problem(const Scenario& scenario);
/// The same for another truck configuration and slot id; nullopt when no slot has that id.
std::optional<ClRrtProblem> make_clrrt_problem(const Scenario& scenario,
                                               const TrailerAxleState& truck,
                                               const std::string& slot_id);

struct ClRrtStats {
  int iterations = 0;        ///< expansion iterations over all trees
  int trees = 0;             ///< trees grown (restarts + 1)
  int nodes = 0;             ///< nodes over all trees (roots included)
  int simulations = 0;       ///< closed-loop simulations (branches, goal runs, shortcuts)
  int solutions = 0;         ///< goal connections found
  int shortcuts = 0;         ///< accepted shortcuts of Algorithm 3
  int collision_checks = 0;  ///< StateValidityChecker calls
  double cost_before_optimization = 0.0;
  double cost = 0.0;  ///< (4.12) of the returned plan
};

/// One maneuver of the plan, in driving order: poses of the truck rear axle and the steering
/// angle applied on the way to each (constant between samples).
struct ClRrtManeuver {
  Direction direction = Direction::Forward;
  std::vector<TruckAxleState> states;
  std::vector<double> steering;
};

/// A branch of the tree as grown (tree time, from the slot), for pictures such as Fig. 4.7.
struct ClRrtTreeEdge {
  Direction direction = Direction::Forward;  ///< direction as simulated from the slot
  std::vector<Point2> truck;                 ///< truck rear axle trace
};

struct ClRrtResult {
  /// Solved (possibly after the stop condition fired), StartInCollision (the truck target is in
  /// collision or beyond the hitch bound), GoalInCollision (the slot root is in collision),
  /// NoSolution (every tree spent its iteration budget without reaching the truck target),
  /// Cancelled or TimeBudgetSpent (the stop condition fired before any solution).
  PlanStatus status = PlanStatus::NoSolution;
  ClRrtStats stats;
  /// Driving order: maneuvers[0] starts near the truck's configuration, the last ends exactly in
  /// the slot. Empty unless solved.
  std::vector<ClRrtManeuver> maneuvers;
  /// Residual between the plan's first pose and the truck target: guidance-point distance [m]
  /// and yaw errors [rad], left to the steering connection (4.5).
  double start_error_distance = 0.0;
  double start_error_beta = 0.0;
  double start_error_delta = 0.0;
  std::vector<ClRrtTreeEdge> tree;  ///< last tree grown, only when record_tree was asked for
  /// Which solution of the tree this is, cheapest first (0 the best; > 0 only when `accept`
  /// rejected the cheaper ones), and whether `accept` took it (true without a predicate).
  int solution_rank = 0;
  bool accepted = true;

  bool solved() const { return status == PlanStatus::Solved; }
};

class ClRrtSearch;
/// The alive branches of a tree, for pictures (Fig. 4.7, 4.10).
std::vector<ClRrtTreeEdge> tree_edges(const ClRrtSearch& search);

/// Closed-loop RRT of section 4.3 for the truck-semitrailer: the tree grows from the slot root
/// towards the truck target (the truck's configuration) by closed-loop simulations of the model (3.1) under
/// the forward or reverse controller, so that the final pose error in the slot is zero and the
/// residual at the start is left to the controller. Deterministic for a seed; thread-safe (solve
/// is const, every run owns its state; the checker must be callable from several threads).
class ClRrtPlanner {
 public:
  ClRrtPlanner(const VehicleParams& vehicle, const ClRrtParams& params = {});

  /// Plans. `stop` is polled once per iteration: when it fires the best solution so far is
  /// returned (status Solved), or stop.stopped_status() when there is none.
  /// `accept` (may be empty) is the caller's verdict on an optimised solution: when it rejects
  /// the best one, up to ClRrtParams::max_alternatives further solutions are optimised and
  /// offered in cost order, and the first accepted is returned; when it rejects every one
  /// offered, the best is returned with `accepted` false.
  using AcceptSolution = std::function<bool(const ClRrtResult&)>;
  ClRrtResult solve(const ClRrtProblem& problem, const StateValidityChecker& checker,
                    std::uint64_t seed, const StopCondition& stop = {},
                    bool record_tree = false, const AcceptSolution& accept = {}) const;

  /// (4.12) of maneuvers ending at the slot root, starting near `truck_target`.
  double cost(const std::vector<ClRrtManeuver>& maneuvers,
              const TrailerAxleState& truck_target) const;

  const ClRrtParams& params() const { return params_; }
  const VehicleParams& vehicle() const { return vehicle_; }

 private:
  VehicleParams vehicle_;
  ClRrtParams params_;
};

}  // namespace dockpilot
