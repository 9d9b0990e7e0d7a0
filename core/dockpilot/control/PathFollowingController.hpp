#pragma once

#include <numbers>
#include <optional>

#include "dockpilot/control/SteeringLimiter.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/path/ReferencePath.hpp"

namespace dockpilot {

/// What a path-following controller reads each period.
struct ControlInput {
  TruckAxleState measured;  ///< measured pose, truck-axle form (world ENU [m], [rad])
  double steering = 0.0;    ///< [rad] measured road-wheel angle (informational)
  double v = 0.0;           ///< [m/s] measured speed, < 0 in reverse
  double dt = 0.01;         ///< [s] time since the previous update (the controller period)
};

/// What it returns: the saturated command plus the internals worth logging and plotting.
struct ControlOutput {
  double steering = 0.0;       ///< [rad] command, within +-alpha_max and the rate bound
  double desired = 0.0;        ///< [rad] the control law's value before saturation
  double lateral_error = 0.0;  ///< [m] guidance point (5.1), > 0 left of the path
  double s = 0.0;              ///< [m] arc length of the guidance point's projection
  double lookahead = 0.0;      ///< [m] scheduled look-ahead L_d (5.5)
  double gamma = 0.0;          ///< [rad] measured hitch angle
  double gamma_ref = 0.0;      ///< [rad] reverse: reference hitch angle (5.7); forward: 0
  double q = 0.0;              ///< reverse: scheduled Q (5.15); forward: 0
  bool past_end = false;       ///< the guidance point's projection is beyond the path end
};

/// A controller for one maneuver of one direction. The plan executor keeps one per direction
/// and, at each maneuver switch, calls reset() with the new maneuver's path; all state (previous
/// projection, previous command) lives in the object and is cleared by reset(). Not thread-safe;
/// one instance per vehicle.
class PathFollowingController {
 public:
  explicit PathFollowingController(const VehicleParams& vehicle);
  virtual ~PathFollowingController() = default;

  /// Direction this controller drives (speed sign it expects).
  virtual Direction direction() const = 0;

  /// Starts a maneuver. `path` is not owned and must outlive the maneuver. The first update()
  /// projects globally unless `start_s` [m] gives the guidance point's arc length.
  void reset(const ReferencePath& path, double initial_steering,
             std::optional<double> start_s = std::nullopt);

  /// One control period. Throws std::logic_error before reset().
  ControlOutput update(const ControlInput& in);

  /// update(in).steering: a saturated angle [rad].
  double steering_command(const ControlInput& in) { return update(in).steering; }

  const VehicleParams& vehicle() const { return vehicle_; }
  double previous_command() const { return limiter_.last(); }

  /// Window of the local projection per update [m]: forward/backward along s from the previous
  /// projection. Large enough for any speed x period of a truck, small enough never to reach
  /// another branch of the path.
  static constexpr double kProjectionWindow = 1.0;
  static constexpr double kProjectionBackWindow = 0.5;

 protected:
  /// The guidance point (5.1): truck rear axle forward, trailer axle reverse.
  virtual Point2 guidance_point(const TruckAxleState& s) const = 0;
  /// The control law: fills out.desired (and the logged internals) from the projection.
  virtual void compute(const ControlInput& in, const Point2& guidance, const PathProjection& proj,
                       ControlOutput& out) = 0;
  /// Called by reset().
  virtual void on_reset() {}

  const ReferencePath& path() const { return *path_; }

  /// wrap_angle() without fmod for the near-range arguments a control step produces [rad].
  static double wrap_pi(double a) {
    constexpr double pi = std::numbers::pi;
    if (a > pi) a -= 2.0 * pi;
    if (a <= -pi) a += 2.0 * pi;
    return a > -pi && a <= pi ? a : wrap_angle(a);
  }

  /// Pure-pursuit heading error beyond +-90 deg (goal behind the guidance point): clamped to
  /// +-90 deg (the tightest pure-pursuit arc), and the turn direction chosen when the goal first
  /// went behind is kept until it is in front again. Without the latch the sign flips when the
  /// goal passes straight behind during a turn-round, and the vehicle swings back (an addition
  /// to the thesis, for the wrong-way circle start).
  double latch_turn(double theta_h);

  VehicleParams vehicle_;

 private:
  const ReferencePath* path_ = nullptr;
  std::optional<double> prev_s_;
  SteeringLimiter limiter_;
  int turn_sign_ = 0;
};

/// (5.5) look-ahead scheduling: L_d = clamp(L_l + k_v |v| + k_e |e_lat|, L_l, L_u) [m].
double scheduled_lookahead(double v, double lateral_error, double k_v, double k_e, double L_l,
                           double L_u);

}  // namespace dockpilot
