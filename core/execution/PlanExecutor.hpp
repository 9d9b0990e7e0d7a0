#pragma once

#include <vector>

#include "control/ForwardPurePursuit.hpp"
#include "control/LongitudinalController.hpp"
#include "control/ReversePurePursuitLq.hpp"
#include "model/PlantModel.hpp"
#include "plan/Plan.hpp"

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
  PlantOptions plant = PlantOptions::lagged();  ///< steering lag and dead time on
  ForwardPurePursuitParams forward;             ///< Table 5.2
  ReversePurePursuitLqParams reverse;           ///< Table 5.2
  LongitudinalParams longitudinal;              ///< 5.3
  double steer_tolerance = 0.01;                ///< [rad] standstill steering is done within this
  double max_steer_time = 10.0;                 ///< [s] standstill steering time limit per maneuver
  double max_maneuver_time = 180.0;             ///< [s] per maneuver
  double max_lateral_error = 5.0;               ///< [m] the run is aborted beyond this
  double record_every = 0.05;                   ///< [s] spacing of the recorded driven samples
  ParkingSuccessCriteria criteria;
};

/// Phase of the maneuver state machine (6.3.1).
enum class DrivePhase { SteeringAtStandstill, Driving, Braking };

/// One recorded sample of the driven trajectory: the plan's sample fields (true state) plus the
/// lateral error of the guidance point and the state-machine phase.
struct DrivenSample {
  PlanSample sample;
  double e_lat = 0.0;  ///< [m] guidance point (truck axle forward, trailer axle reverse), > 0 left
  int maneuver = 0;
  DrivePhase phase = DrivePhase::Driving;
};

/// (5.1) over the whole run; angles in degrees as the thesis reports them.
struct ExecutionMetrics {
  double ef_lat_m = 0.0;      ///< |e_lat| at the end of the last maneuver
  double ef_beta_deg = 0.0;   ///< |beta - beta_final| at the end
  double ef_delta_deg = 0.0;  ///< |delta - delta_final| at the end
  double mo_lat_m = 0.0;      ///< largest |e_lat| while driving, over all maneuvers
  double mae_lat_m = 0.0;     ///< IAE_lat / T (T = driving time)
  double iae_lat = 0.0;       ///< [m s] sum over maneuvers of the integral of |e_lat| dt
  double duration_s = 0.0;    ///< [s] total run time including standstill steering
  bool success = false;       ///< completed and all criteria of 5.1 met
};

enum class ExecutionStatus { Completed, Jackknife, Diverged, Timeout, InvalidPlan };
const char* to_string(ExecutionStatus s);

struct ExecutionResult {
  ExecutionStatus status = ExecutionStatus::InvalidPlan;
  ExecutionMetrics metrics;
  std::vector<DrivenSample> driven;
};

/// Drives a whole multi-maneuver plan on the plant model with the maneuver state machine of
/// 6.3.1: at each maneuver start the truck steers at standstill to the maneuver's initial
/// steering angle, then drives (forward: adaptive pure pursuit on the truck axle; reverse: pure
/// pursuit + LQ on the trailer axle; the guidance point and controller switch with the
/// direction) following the plan's speed profile with the gas-pedal PD control, hands over to
/// the PI brake control of (5.16) where the profile decelerates, stops precisely at the maneuver
/// end and counts the next maneuver. Deterministic (the plant's noise is seeded).
class PlanExecutor {
 public:
  PlanExecutor(const VehicleParams& vehicle, ExecutionParams params = {});
  /// Runs `plan` from the true initial configuration `start` (trailer-axle form).
  ExecutionResult run(const Plan& plan, const TrailerAxleState& start) const;
  const ExecutionParams& params() const { return params_; }

 private:
  VehicleParams vehicle_;
  ExecutionParams params_;
};

}  // namespace dockpilot
