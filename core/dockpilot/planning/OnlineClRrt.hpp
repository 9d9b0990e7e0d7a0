#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "dockpilot/collision/ObstacleChecker.hpp"
#include "dockpilot/collision/StateValidityChecker.hpp"
#include "dockpilot/collision/VehicleFootprint.hpp"
#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/planning/ClRrtPlanner.hpp"
#include "dockpilot/planning/PlanPostProcessor.hpp"
#include "dockpilot/scene/Scenario.hpp"
#include "dockpilot/trajectory/SpeedProfile.hpp"

namespace dockpilot {

class ClRrtSearch;

/// Parameters of OnlineClRrt (4.3.3). Defaults in brackets; lengths [m], times [s].
struct OnlineClRrtParams {
  /// Tree growth (Tables 4.1, 6.2) and the initialisation's outer loop (Table 6.1:
  /// iterations_per_tree per tree, restarted while nothing is found). The goal tolerances are
  /// tighter than Table 6.3's [0.25 m / 0.08 / 0.12 rad forward, 0.3 m / 0.1 / 0.15 rad
  /// reverse]: a new trajectory starts where the truck stands, possibly between obstacles, and
  /// its start residual is left to the controller with nothing in between to absorb it.
  ClRrtParams planner = online_planner();
  static ClRrtParams online_planner() {
    ClRrtParams p;
    p.goal_forward = {0.25, 0.08, 0.12};
    p.goal_reverse = {0.3, 0.10, 0.15};
    // Trajectories the lagged plant can track (ClRrtParams::root_straight and
    // max_reverse_driven_hitch): the last 20 m into the slot straight, reverse curves no
    // sharper than a 0.22 rad hitch angle. Dynamic suite (OnlineParkingSimulationTest):
    // without them 7 of 50 scenes met 5.1 (final truck-yaw errors of 10-15 deg, MO_lat
    // 0.5 m on reverse curves).
    p.root_straight = 20.0;
    p.max_reverse_driven_hitch = 0.22;
    // Full forward steering authority (BranchSimulatorParams::forward_steering_reserve): with
    // the offline planner's 0.04 rad reserve the dynamic suite met 5.1 in 42 of 50 scenes
    // against 46 without (dynamic_s1_13 and _47 then timed out, 16, 23 and 41 missed 5.1).
    p.simulation.forward_steering_reserve = 0.0;
    return p;
  }
  /// Expansion iterations per update while a trajectory exists [25]: bounds the work of one
  /// control frame (also bounded by the caller's stop condition).
  int iterations_per_update = 25;
  /// Expansion iterations per update while no trajectory exists yet (initialisation) [1500].
  int init_iterations_per_update = 1500;
  /// Edge of the hash-table cells that index nodes (4.3.3.1) [2 m].
  double node_cell = 2.0;
  /// An object's effective zone for the tree update: its shape grown by its safety zone and
  /// by half the vehicle's width, swept over [now, now + zone_horizon] [2 s].
  double zone_horizon = 2.0;
  /// Tree sampling (4.3.3.2): when more than max_nodes nodes are alive, keep_nodes are drawn
  /// with a normal law of standard deviation keep_sigma about the truck [900, 450, 30 m]
  /// (their paths to the root are kept too) and the rest is removed.
  int max_nodes = 900;
  int keep_nodes = 450;
  double keep_sigma = 30.0;
  /// Stored candidate trajectories (4.3.3.3), cheapest first, re-checked every update [4].
  int max_candidates = 4;
  /// Shortcut attempts (Algorithm 3) spent on each new candidate [8].
  int candidate_shortcuts = 8;
  /// Feasibility check against the objects' predictions: how far ahead [20 s]; spacing of the
  /// checked poses as the largest footprint displacement between them [0.5 m]; time step of
  /// the predictions [0.1 s]. Both discretisations are covered by growing the footprint.
  double horizon = 20.0;
  double check_spacing = 0.5;
  double time_step = 0.1;
  /// The truck passes a pose in a window about its nominal time tau (speed profile from the
  /// truck's progress): [tau - early - early_rate tau, tau + late + late_rate tau] [0.5 s,
  /// 0.1, 1.5 s, 0.25]; resume_delay [3 s] is added to the late side while the truck stands.
  double early = 0.5;
  double early_rate = 0.1;
  double late = 1.5;
  double late_rate = 0.25;
  double resume_delay = 3.0;
  /// [m/s^2] deceleration of a smooth stop [0.8] and of an emergency stop [3.0].
  double comfort_decel = 0.8;
  double emergency_decel = 3.0;
  /// [m] a smooth stop ends at least this far before the first predicted collision [1.5].
  double stop_margin = 1.5;
  /// [m/s] below this the truck counts as standing [0.05].
  double standstill_speed = 0.05;
  /// [s] the truck stands blocked this long before a stored candidate is switched to [0]: > 0
  /// prefers waiting for an object that is about to pass (a pedestrian crossing) to a detour
  /// that may be far longer; the candidates are kept checked meanwhile.
  double switch_after = 0.0;
  /// New trajectories go through the offline chain (PlanPostProcessor, as every offline plan):
  /// closed-loop connection from the truck's pose (4.5) and at the junctions, beta-spline
  /// smoothing (4.6) with re-check [true]; then the speed profile (4.7) with `speed`. A
  /// candidate is post-processed again from the truck's actual pose when it is switched to.
  bool post_process = true;
  /// [PlanPostProcessor::default_limits(): the cruise speed demands at most 40 % of the
  /// steering rate, the controllers keep the rest for the lagged plant].
  SpeedLimits speed = online_limits();
  static SpeedLimits online_limits() {
    SpeedLimits l = PlanPostProcessor::default_limits();
    l.v_min = 0.5;
    return l;
  }
  /// How the post-processing joins a new trajectory to the truck's pose [Rollout: the offline
  /// chain; the controllers follow the tree's trajectory as their reference from the truck's
  /// pose and the plan is their closed-loop rollout on model (3.1), accepted only when it is
  /// collision-free and ends at the planned end within RolloutAcceptance - what the truck drives
  /// is then what was checked]. The rollout cuts the tree's curves a little, so it can graze an
  /// object the tree's trajectory cleared (a detour around a standing car): a rolled-out plan
  /// with a predicted conflict, or one that is not drivable, is replaced by the fallback below.
  ConnectionMode connection = ConnectionMode::Rollout;
  /// Tried when the `connection` plan is not drivable from the truck's pose or conflicts with
  /// the objects' predictions of the frame [true: the merging connection of 4.5, which keeps
  /// the tree's trajectory (and its clearance) and may leave a start or junction residual to the
  /// controller]. Dynamic suite (seed 1): Merging alone 34 of 50 within 5.1.
  bool merging_fallback = true;
  /// With merging_fallback: a conflict-free rolled-out plan whose profiled duration exceeds this
  /// factor times the merging plan's is replaced by the latter [1.3; <= 0: never]. The rollout's
  /// steering can saturate its rate where the tree's trajectory changes curvature abruptly, and
  /// the speed profile (4.7, 40 % of the steering rate) then caps that maneuver's cruise speed
  /// at a crawl: 0.23 m/s over 100 m, follower timeouts in 12 of 50 suite scenes.
  double fallback_slowdown = 1.3;
  /// [s] the initialisation takes a merging-fallback candidate only this long after the first
  /// candidate was found, when no rolled-out one has come meanwhile [30]: the rollout is the
  /// controllers' prediction of the drive, and a tree trajectory whose rollout collides or ends
  /// off the slot (RolloutAcceptance) is driven with the same controllers - 4 of the 5 parked suite runs that missed 5.1 on MO_lat / MAE_lat
  /// (0.55-1.0 m) drove such a first trajectory. The truck stands meanwhile; the offline search
  /// (DrivablePlanSearch) accepts only drivable rollouts for the same reason. 10 s: 45 of 50
  /// within 5.1 and one static contact (dynamic_s1_15, whose rollout came later); 30 s: 46, none.
  double init_drivable_wait = 30.0;
};

/// What the control loop does until the next update.
enum class OnlineAction {
  Continue,       ///< follow the current trajectory (resume it if the truck was stopped)
  Switched,       ///< follow OnlineVerdict::trajectory from now on (given at standstill only)
  SmoothStop,     ///< brake at OnlineVerdict::decel to stand within OnlineVerdict::stop_distance
  EmergencyStop,  ///< brake at OnlineVerdict::decel (the emergency deceleration) now
};
const char* to_string(OnlineAction a);

enum class OnlineReason {
  None,                  ///< nothing predicted on the current trajectory
  Resumed,               ///< Continue after a stop: the current trajectory is feasible again
  NoTrajectory,          ///< no trajectory yet (initialisation still growing the tree)
  PredictedCollision,    ///< a collision is predicted ahead on the current trajectory
  NoFeasibleTrajectory,  ///< current and stored trajectories infeasible, no comfortable stop
};
const char* to_string(OnlineReason r);

/// The truck as the control loop sees it this frame.
struct OnlineTruckState {
  TruckAxleState state;  ///< measured pose (truck-axle form, world ENU [m], yaw CCW [rad])
  double speed = 0.0;    ///< [m/s] measured speed, < 0 in reverse
  /// Active maneuver of the current trajectory as the follower reports it (PlanFollower::
  /// maneuver()); -1 = unknown, then the planner tracks the progress itself.
  int maneuver = -1;
};

/// A candidate trajectory with the pose it starts from.
struct OnlineCandidate {
  Plan plan;             ///< speed profile applied, t = 0 at its start
  Plan raw;              ///< the tree's trajectory before post-processing
  TruckAxleState start;  ///< configuration it was planned from (the tree's goal then)
  double cost = 0.0;     ///< (4.12)
  /// The plan is the accepted closed-loop rollout (connection Rollout), not the fallback.
  bool rolled = false;
};

/// Figures of one update.
struct OnlineStats {
  int alive_nodes = 0;          ///< nodes in the tree after the update
  int removed_by_objects = 0;   ///< nodes removed by the effective zones (with their subtrees)
  int removed_by_sampling = 0;  ///< nodes removed by the tree sampling
  int iterations = 0;           ///< expansion iterations this update
  int new_candidates = 0;       ///< solutions turned into candidates this update
  int candidates = 0;           ///< stored candidates after the update
  int dropped_candidates = 0;   ///< candidates found infeasible or passed this update
};

/// Result of OnlineClRrt::update.
struct OnlineVerdict {
  OnlineAction action = OnlineAction::SmoothStop;
  OnlineReason reason = OnlineReason::NoTrajectory;
  /// Switched: the trajectory to follow from now on (a solved Plan with a speed profile; its
  /// first pose is within the goal tolerances of Table 6.3 of the truck's configuration).
  std::optional<Plan> trajectory;
  /// SmoothStop: [m] truck travel along the current trajectory within which to stand (0 when
  /// already standing). EmergencyStop: the travel needed at decel.
  double stop_distance = 0.0;
  /// [m/s^2] deceleration to command (magnitude): SmoothStop at most comfort_decel,
  /// EmergencyStop emergency_decel.
  double decel = 0.0;
  /// First predicted collision on the current trajectory, if any: travel [m] and nominal time
  /// [s] from the truck's position, and the object's id.
  double conflict_distance = std::numeric_limits<double>::infinity();
  double conflict_time = std::numeric_limits<double>::infinity();
  std::string conflict_object;
  OnlineStats stats;
};

/// Online CL-RRT (thesis 4.3.3): keeps the CL-RRT tree (rooted at the slot) alive while the
/// truck drives and replans around moving objects with predicted trajectories.
///
/// Each update(), in this order:
///  1. tree update (4.3.3.1, Fig. 4.10): nodes are indexed by occupancy cell in a hash table;
///     the cells an object's effective zone covers over the next zone_horizon seconds give the
///     nodes to delete, and each goes with its whole subtree (their paths to the slot are cut);
///  2. tree sampling (4.3.3.2): above max_nodes, keep_nodes nodes are drawn with a normal law
///     about the truck and the rest removed, so the tree stays bounded;
///  3. feasibility check of the current trajectory from the truck's progress against every
///     object's predicted trajectory (footprints at the times the truck passes, with windows for
///     timing uncertainty, the final standstill included), and of every stored candidate; the
///     infeasible candidates are deleted (4.3.3.3);
///  4. the decision: the current trajectory is kept while it is feasible (Continue; Resumed after
///     a stop). When a collision is predicted on it the truck stops smoothly before it
///     (SmoothStop), or with the emergency deceleration when a smooth stop before it is no longer
///     possible (EmergencyStop, reason NoFeasibleTrajectory). At standstill the cheapest feasible
///     candidate starting at the truck's configuration is switched to (Switched); while there is
///     none the truck keeps standing (SmoothStop, stop_distance 0); when the current trajectory
///     becomes feasible again the truck resumes it (Continue, Resumed);
///  5. expansion (4.3.3.3): a bounded number of CL-RRT iterations on the inherited tree, with
///     the goal at the pose where the truck would stand after a smooth stop (or where it stands);
///     new solutions become candidates (at most max_candidates, cheapest kept).
/// The first updates initialise (offline CL-RRT, 4.3.3.2): until a feasible trajectory exists the
/// verdict is SmoothStop / NoTrajectory, then Switched with the first trajectory.
///
/// The caller owns time: `now_s` is the time of the frame on the clock of the objects'
/// predictions (TimedPose::t), `stop` bounds the work of the call; core reads no clock.
/// Deterministic for a seed and the same sequence of calls. Not thread-safe. The planner never
/// commands the vehicle: it returns a verdict the control loop turns into commands (braking at
/// decel, following a trajectory with PlanFollower).
class OnlineClRrt {
 public:
  /// `problem`: slot, workspace, grid and the truck's initial configuration. `static_checker`:
  /// the static environment only (workspace, grid, static obstacles; it must not know the
  /// moving objects, which come with each update), kept by reference. `safety`: the effective
  /// safety zone per object type. Throws std::invalid_argument for invalid parameters.
  OnlineClRrt(const VehicleParams& vehicle, const OnlineClRrtParams& params,
              const ClRrtProblem& problem, const StateValidityChecker& static_checker,
              const SafetyZones& safety, std::uint64_t seed);
  ~OnlineClRrt();
  OnlineClRrt(const OnlineClRrt&) = delete;
  OnlineClRrt& operator=(const OnlineClRrt&) = delete;

  /// One control frame at time now_s [s] with the truck's state and the moving objects (pose and
  /// prediction on the same clock; an object without prediction is taken as standing with the
  /// unpredicted extra zone). Throws std::invalid_argument (naming the field) for an invalid
  /// object, like ObstacleChecker.
  OnlineVerdict update(double now_s, const OnlineTruckState& truck,
                       const std::vector<DynamicObstacle>& objects,
                       const StopCondition& stop = {});

  /// Follows `trajectory` from now on instead of growing a first one (the initialisation of
  /// 4.3.3.2): e.g. the offline plan a run executes (solved, speed profile applied, t = 0 at its
  /// start, the truck at its first sample). Stored candidates are dropped and the progress
  /// restarts at its first sample; the tree is kept. Throws std::invalid_argument for an unsolved
  /// plan or one without samples.
  void adopt(Plan trajectory);

  /// The trajectory being followed (after the first Switched or adopt()), t = 0 at its start.
  const std::optional<Plan>& current() const { return current_; }
  /// What the truck drives when it resumes after a stop: the rest of current() from the tracked
  /// progress, re-profiled from standstill (4.7), and the index in current() of its first
  /// maneuver (a maneuver with fewer than 3 samples left is skipped). nullopt without a current
  /// trajectory.
  struct Rest {
    Plan plan;
    int first_maneuver = 0;
  };
  std::optional<Rest> rest_of_current() const;
  const std::vector<OnlineCandidate>& candidates() const { return candidates_; }
  /// The truck's progress on current() as tracked in the last update: maneuver and sample.
  int progress_maneuver() const { return cursor_.maneuver; }
  int progress_sample() const { return cursor_.sample; }
  /// The alive branches, for pictures like Fig. 6.9 / 6.10.
  std::vector<ClRrtTreeEdge> tree() const;
  /// Truck-axle positions of the nodes the effective zones removed in the last update (the red
  /// squares of Fig. 4.10).
  const std::vector<Point2>& last_removed() const { return last_removed_; }
  const OnlineClRrtParams& params() const { return params_; }

  /// First predicted collision of `plan` driven from sample `sample` of maneuver `maneuver` at
  /// now_s with the truck standing or not: travel [m] and nominal time [s] to it, nullopt when
  /// the plan is feasible up to the horizon. Uses the objects of the last update. Public for
  /// tests and pictures.
  struct Conflict {
    double distance = 0.0;
    double time = 0.0;
    std::string object;
  };
  std::optional<Conflict> first_conflict(const Plan& plan, int maneuver, int sample, double now_s,
                                         bool standing) const;

 private:
  struct Cursor {
    int maneuver = 0;
    int sample = 0;
  };
  void index_new_nodes();
  int remove_in_zones(double now_s, const std::vector<DynamicObstacle>& objects);
  int sample_tree(const TruckAxleState& truck);
  void grow(int iterations, const StopCondition& stop, OnlineStats& stats);
  void track(const OnlineTruckState& truck);
  /// Pose at `distance` [m] of truck travel ahead of the cursor on the current trajectory.
  TruckAxleState pose_ahead(double distance) const;
  /// No object predicted within its zone of the truck standing at s from from_s [s] on, over
  /// the horizon.
  bool standing_safe(const TruckAxleState& s, double from_s) const;
  bool near(const TruckAxleState& a, const TruckAxleState& b, Direction dir) const;
  /// The tree's trajectory as a Plan (before post-processing).
  Plan raw_plan(const std::vector<ClRrtManeuver>& maneuvers) const;
  /// `raw` post-processed for a truck standing at `start`; nullopt when the connection from
  /// there collides or jackknifes (the candidate is then not drivable from that pose).
  /// Tries `connection`, then (merging_fallback) Merging when the first is not drivable or has
  /// a predicted conflict with the objects of this frame at now_s.
  std::optional<Plan> make_plan(const Plan& raw, const TruckAxleState& start, double now_s,
                                bool* rolled = nullptr) const;
  std::optional<Plan> post_process(const Plan& raw, const TruckAxleState& start,
                                   ConnectionMode mode) const;
  std::int64_t cell_key(double x, double y) const;

  /// The tree's checker: the static environment, and the objects' effective zones of this frame
  /// (over [now, now + zone_horizon]), so that growth does not refill what the update removed.
  class ZoneChecker : public StateValidityChecker {
   public:
    ZoneChecker(const StateValidityChecker& s, const VehicleFootprint& f) : static_(s), fp_(f) {}
    bool is_valid(const TruckAxleState& s) const override;
    bool is_motion_valid(const TruckAxleState& a, double ta, const TruckAxleState& b,
                         double tb) const override;
    const ObstacleChecker* objects = nullptr;
    double now = 0.0;
    double horizon = 0.0;

   private:
    bool zone_free(const TruckAxleState& s) const;
    const StateValidityChecker& static_;
    const VehicleFootprint& fp_;
  };

  VehicleParams vehicle_;
  OnlineClRrtParams params_;
  ClRrtProblem problem_;
  const StateValidityChecker& static_checker_;
  SafetyZones safety_;
  VehicleFootprint footprint_;
  ZoneChecker zone_checker_;
  std::unique_ptr<ClRrtSearch> search_;
  std::unique_ptr<ObstacleChecker> objects_;
  std::vector<DynamicObstacle> object_list_;
  std::unordered_map<std::int64_t, std::vector<int>> cell_nodes_;  // 4.3.3.1 hash table
  std::size_t indexed_upto_ = 0;
  std::optional<Plan> current_;
  Cursor cursor_;
  std::vector<OnlineCandidate> candidates_;
  std::vector<Point2> last_removed_;
  TruckAxleState truck_;
  double speed_ = 0.0;
  double now_ = 0.0;  // [s] time of the frame being updated
  bool stopped_for_conflict_ = false;
  double blocked_since_ = -1.0;  // [s] run time the truck first stood blocked, < 0 none
  bool optimize_ = true;
  int init_iterations_ = 0;  // iterations of the current initialisation tree
  double init_since_ = -1.0;  // [s] when the initialisation found its first candidate, < 0 none
};

}  // namespace dockpilot
