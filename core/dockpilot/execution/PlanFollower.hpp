#pragma once

#include <memory>
#include <vector>

#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/LongitudinalController.hpp"
#include "dockpilot/control/PathFollowingMetrics.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"
#include "dockpilot/model/PlantModel.hpp"
#include "dockpilot/plan/Plan.hpp"

namespace dockpilot {

/// Success criteria of a parking run (5.1).
struct ParkingSuccessCriteria {
  double ef_lat = 0.10;                            ///< [m]
  double ef_beta = 3.0 * 3.14159265358979 / 180;   ///< [rad]
  double ef_delta = 3.0 * 3.14159265358979 / 180;  ///< [rad]
  double mo_lat = 0.40;                            ///< [m]
  double mae_lat = 0.10;                           ///< [m]
};

/// Parameters of a closed-loop run of a whole plan.
struct ExecutionParams {
  PlantOptions plant = PlantOptions::lagged();  ///< steering lag and dead time on (PlanExecutor)
  ForwardPurePursuitParams forward;             ///< Table 5.2
  ReversePurePursuitLqParams reverse;           ///< Table 5.2
  LongitudinalParams longitudinal;              ///< 5.3
  double steer_tolerance = 0.01;                ///< [rad] standstill steering is done within this
  double max_steer_time = 10.0;                 ///< [s] standstill steering time limit per maneuver
  /// A maneuver's driving time limit is derived from the plan: factor x its profiled duration
  /// (speed profile 4.7; its length at 0.5 m/s when it has none) + margin [s]. A fixed limit
  /// stopped plans whose maneuvers legitimately take 180-290 s short of the slot.
  double maneuver_time_factor = 2.0;
  double maneuver_time_margin = 30.0;  ///< [s]
  double max_lateral_error = 5.0;      ///< [m] the run is aborted beyond this
  double record_every = 0.05;          ///< [s] spacing of the recorded driven samples
  ParkingSuccessCriteria criteria;
  MetricsDefinition metrics;  ///< on_path_tolerance decides how MO_lat treats a maneuver's start
};

/// Phase of the maneuver state machine (6.3.1).
enum class DrivePhase { SteeringAtStandstill, Driving, Braking };

/// (5.1) over the whole run; angles in degrees as the thesis reports them.
struct ExecutionMetrics {
  /// |e_lat| at the end of the last maneuver, from `final_state` (the guidance point's offset
  /// from the last maneuver's path, extended along its end tangent)
  double ef_lat_m = 0.0;
  double ef_beta_deg = 0.0;   ///< |beta - beta_final| at the end
  double ef_delta_deg = 0.0;  ///< |delta - delta_final| at the end
  /// (5.1): the largest MO_lat_k over the maneuvers. MO_lat_k is the largest |e_lat| from the
  /// rise time on: for a maneuver that starts on the path (|e_lat| <= on_path_tolerance) the
  /// whole maneuver; for one that starts off it (the junction residual) the part after the
  /// first crossing of the path, or the whole maneuver when it never crosses (no rise).
  double mo_lat_m = 0.0;
  double mae_lat_m = 0.0;   ///< IAE_lat / T (T = driving time)
  double iae_lat = 0.0;     ///< [m s] sum over maneuvers of the integral of |e_lat| dt
  double duration_s = 0.0;  ///< [s] total run time including standstill steering
  bool success = false;     ///< completed and all criteria of 5.1 met
};

/// (5.1) of a run driven by several followers in turn (the online replanner restarts the
/// follower when the truck resumes or switches trajectory): add() each replaced follower's
/// metrics; combined() with the last one's gives the run's: final errors from the last, the
/// largest MO_lat, IAE summed, MAE over the summed driving time, success re-evaluated (`completed`:
/// the last follower finished Completed).
struct MetricsAccumulator {
  double mo_lat_m = 0.0, iae_lat = 0.0, drive_time_s = 0.0;
  void add(const ExecutionMetrics& m);
  ExecutionMetrics combined(ExecutionMetrics last, bool completed,
                            const ParkingSuccessCriteria& c) const;
};

/// StoppedForContact: the executor's FootprintGuard predicted a contact and stopped the truck
/// (PlanExecutor, the daemon's control loop); the follower itself never returns it.
enum class ExecutionStatus {
  Completed,
  Jackknife,
  Diverged,
  Timeout,
  InvalidPlan,
  StoppedForContact
};
const char* to_string(ExecutionStatus s);

/// What the truck reports each period (measured, never the simulator's truth).
struct FollowerFeedback {
  TruckAxleState measured;  ///< pose, truck-axle form (world ENU [m], yaw CCW from +x [rad])
  double steering = 0.0;    ///< [rad] measured road-wheel angle
  double speed = 0.0;       ///< [m/s] measured speed, < 0 in reverse
};

/// One period's command of the state machine and controllers.
struct FollowerCommand {
  /// [rad] road-wheel steering target: while driving the controller's output (within
  /// +-alpha_max and the rate bound); at standstill the maneuver's initial angle clamped to
  /// +-alpha_max (the actuator's rate limit moves the wheels there).
  double steering = 0.0;
  double accel = 0.0;    ///< [m/s^2] commanded dv/dt, gear sign applied (> 0 speeds up forward)
  int gear = 0;          ///< +1 forward, -1 reverse, 0 neutral (standstill steering)
  double v_ref = 0.0;    ///< [m/s] profile speed at the guidance point, gear sign applied
  bool braking = false;  ///< the brake control of (5.16) is active
  DrivePhase phase = DrivePhase::SteeringAtStandstill;
  int maneuver = 0;    ///< index of the active maneuver in the plan
  double e_lat = 0.0;  ///< [m] guidance-point lateral error (last driving value at standstill)
  double s = 0.0;      ///< [m] guidance point's arc length along the maneuver (0 at standstill)
};

/// The maneuver state machine of 6.3.1 and the controllers of chapter 5, one control period at a
/// time, for any truck (the plant model in PlanExecutor, a real or simulated truck on CAN in the
/// daemon). At each maneuver start the truck steers at standstill to the maneuver's initial
/// steering angle, then drives (forward: adaptive pure pursuit on the truck axle; reverse: pure
/// pursuit + LQ on the trailer axle) following the plan's speed profile with the gas-pedal PD
/// control, hands over to the PI brake control of (5.16) where the profile decelerates, stops
/// precisely at the maneuver end and counts the next maneuver. Accumulates the (5.1) metrics.
/// Never reads a clock: time advances by the dt passed to step(). Not copyable (the controllers
/// hold a pointer to the active maneuver's path).
class PlanFollower {
 public:
  /// `plan` must be solved with a speed profile applied (the v of its samples); an unsolved or
  /// empty plan makes the follower finish at once with InvalidPlan.
  PlanFollower(const VehicleParams& vehicle, const ExecutionParams& params, const Plan& plan);
  ~PlanFollower();
  PlanFollower(const PlanFollower&) = delete;
  PlanFollower& operator=(const PlanFollower&) = delete;

  /// One control period of dt [s]: the command to apply until the next call. After the run has
  /// finished (see finished()) it returns a standstill command (gear 0, accel 0, steering held).
  FollowerCommand step(const FollowerFeedback& feedback, double dt);

  /// The run has ended: the last maneuver stopped precisely (Completed), or a failure
  /// (Jackknife: |gamma| > gamma_max measured; Diverged: |e_lat| > max_lateral_error; Timeout:
  /// a maneuver drove longer than maneuver_time_limit()).
  bool finished() const { return finished_; }
  /// Completed while running; the outcome once finished().
  ExecutionStatus status() const { return status_; }

  /// (5.1) so far; `final_state` is the truck's pose at the end (for ef_beta, ef_delta) and
  /// `duration_s` [s] the run's total time. success needs finished() with Completed.
  ExecutionMetrics metrics(const TruckAxleState& final_state, double duration_s) const;

  /// [m] the guidance point's latest lateral error (kept through standstill phases).
  double lateral_error() const { return last_e_; }
  int maneuver() const { return maneuver_; }
  /// [m] guidance-point arc left in the active maneuver as of the last driving command (its
  /// length before it starts): how far the truck still drives before it stops.
  double remaining_distance() const { return remaining_; }
  /// The closed-loop prediction from the measured state: the active maneuver's controller
  /// (fresh instances, same parameters) on model (3.1) at the measured speed for `horizon` [s]
  /// in steps of dt [s], up to the maneuver's end. Empty at standstill or before driving. What
  /// the truck will do if the plant follows the model; FootprintGuard checks it.
  std::vector<TruckAxleState> predict(const FollowerFeedback& fb, double horizon, double dt) const;
  /// [s] driving time limit of maneuver k (ExecutionParams::maneuver_time_factor / _margin).
  double maneuver_time_limit(int k) const;
  int maneuver_count() const { return static_cast<int>(plan_.maneuvers.size()); }
  DrivePhase phase() const { return phase_; }
  const Plan& plan() const { return plan_; }
  const ExecutionParams& params() const { return params_; }

 private:
  struct Active;
  bool begin_maneuver(const FollowerFeedback& fb);
  FollowerCommand standstill(const FollowerFeedback& fb) const;

  VehicleParams vehicle_;
  ExecutionParams params_;
  Plan plan_;
  ForwardPurePursuit fwd_ctrl_;
  ReversePurePursuitLq rev_ctrl_;
  LongitudinalController lc_;
  std::unique_ptr<Active> active_;  // path + profile of the current maneuver
  int maneuver_ = 0;
  DrivePhase phase_ = DrivePhase::SteeringAtStandstill;
  double phase_t_ = 0.0;  // [s] time in the current phase (standstill steering / driving)
  bool finished_ = false;
  ExecutionStatus status_ = ExecutionStatus::Completed;
  bool diverged_ = false;  // the last driving command had |e_lat| beyond the bound
  bool drove_ = false;     // the last command was a driving one (gamma checked after it)
  double last_e_ = 0.0;
  double remaining_ = 0.0;
  double last_s_ = 0.0;
  double last_steering_ = 0.0;
  double iae_ = 0.0, drive_time_ = 0.0, mo_ = 0.0;
  // MO_lat_k of the maneuver being driven (see ExecutionMetrics::mo_lat_m).
  struct Overshoot {
    bool started = false, crossed = false;
    double e0 = 0.0, max_all = 0.0, max_after = 0.0;
    void add(double e);
    double value(double on_path_tolerance) const;
  } overshoot_;
};

}  // namespace dockpilot
