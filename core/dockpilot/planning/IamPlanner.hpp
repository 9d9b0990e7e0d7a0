#pragma once

#include <vector>

#include "dockpilot/planning/HitchAngleSolution.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace dockpilot {

/// Parameters of the Iterative Analytical Method (4.2). Lengths [m], angles [rad].
struct IamParams {
  /// Planning steering bound alpha_max,all [rad]. 6.3: it is (5.14) at gamma_max,all = 45 deg,
  /// i.e. the steering angle whose steady-state hitch angle is gamma_max (0.289 rad for the
  /// Table 5.1 truck), so the planned curvature never demands more than the hitch can hold and
  /// the controllers keep authority. <= 0 selects that default.
  double alpha_plan = 0.0;
  int k4_levels = 6;       ///< K4 tried from K4,max (4.5) down to 0 in this many steps
  double k3_factor = 0.8;  ///< K3 <- K3 * k3_factor after a collision or an M1/M2 failure
  int k3_max_levels = 8;   ///< at most this many K3 levels (also bounded by the workspace)
  double sample_ds = 0.1;  ///< [m] spacing of the plan's dense samples
  double check_ds = 1.0;   ///< [m] spacing of the swept collision checks (the checker subdivides)
  double escape_margin = 0.5;  ///< [m] travelled beyond the first pose with the bumper out
  // M1/M2 solution.
  double tol_position = 0.02;   ///< [m] accepted residual of the truck position at P2
  double tol_angle = 0.03;      ///< [rad] accepted residual of the hitch angle at P2 (left to the
                                ///< reverse controller, whose LQ part stabilises it)
  int nm_max_evals = 120;       ///< Nelder-Mead evaluations per start
  int newton_iterations = 8;    ///< Newton polish of the converged simplex
  int max_solutions_tried = 2;  ///< converged M1/M2 candidates (the search stops there)
};

/// The four-maneuver driver-practice planner of 4.2, solved backwards from the slot so that the
/// final configuration error is exactly zero:
///  - M4 (escape, driven forward out of the slot in planning time): curvature from K4,max of
///    (4.5) downwards until collision-free, then shrunk to the first pose where the trailer's
///    rear bumper centre has crossed the slot entrance (+ escape_margin). (4.6)'s t_sim is the
///    minimum simulated length; the simulation continues until the bumper is out, because slots
///    deeper than L1 + L2 - H (the DockPilot default 18 m) need more.
///  - M3: curvature from K3,max = tan(alpha_plan) / L2 downwards, length (4.7) so that the truck
///    ends perpendicular to the slot axis.
///  - M1, M2 (forward, driving order from the truck): constant curvatures K1, K2 and lengths s1,
///    s2 reaching P2, the start of M3. As in the thesis, the heading and the component of the
///    truck position across the chord of M2 are solved in closed form for K2, s2 given (K1, s1);
///    the reduced cost is C = e_pos^2 + e_gamma^2 over (K1, s1), minimised by Nelder-Mead from a
///    fixed grid of starts and polished by Newton steps. The hitch angle comes from the exact
///    constant-curvature solution (HitchAngleSolution, parameters.md slip 6) integrated forward
///    from the truck's hitch angle (the stable direction), so the residual e_gamma is what
///    the truck would really show at P2.
///  - If M1/M2 have no solution within the bounds (or it collides), K3 is lowered; both escape
///    sides are tried and the cheaper plan is kept.
/// The whole search is deterministic: same input, same output bit for bit. Collision checking
/// goes through the StateValidityChecker only. The plan has two maneuvers: forward (M1 + M2) and
/// reverse (M3 + M4).
class IamPlanner : public Planner {
 public:
  explicit IamPlanner(const VehicleParams& vehicle, IamParams params = {});

  std::string name() const override { return "iam"; }
  Plan plan(const PlanningRequest& request, PlannerData* data = nullptr) const override;

  /// (4.5): |(w_park - w_truck) / (0.25 (w_park^2 - w_truck^2) + h_park^2)| [1/m].
  static double k4_max(double w_park, double w_truck, double h_park);
  /// (4.6): t_sim V = asin(K (L1 + L2 - H)) / K [m] (the limit L1 + L2 - H for K -> 0;
  /// pi / (2 K) when K (L1 + L2 - H) >= 1).
  double escape_length(double K) const;
  /// The planning curvature bound K3,max = tan(alpha_plan) / L2 [1/m].
  double k3_max() const;

  /// Result of the M1/M2 solve (exposed for tests).
  struct TwoArcSolution {
    bool ok = false;
    double K1 = 0.0, s1 = 0.0, K2 = 0.0, s2 = 0.0;
    double e_pos = 0.0;    ///< [m] residual truck position at P2
    double e_gamma = 0.0;  ///< [rad] residual hitch angle at P2
    int evaluations = 0;
  };
  /// All converged (K1, s1, K2, s2) from `from` (forward) to `to`, best (shortest) first.
  std::vector<TwoArcSolution> solve_two_arcs(const TruckAxleState& from, const TruckAxleState& to,
                                             int* evaluations) const;

  const IamParams& params() const { return params_; }

 private:
  VehicleParams vehicle_;
  IamParams params_;
  HitchAngleSolution hitch_;
  double alpha_plan_;
};

}  // namespace dockpilot
