#pragma once

#include <string>

#include "dockpilot/execution/PlanExecutor.hpp"
#include "dockpilot/plan/Plan.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::io {

/// Colours of run_svg(), as in Figure 6.26 (tests look for them).
namespace run_colours {
inline constexpr const char* kPlannedForward = "#000000";  ///< planned path, forward maneuvers
inline constexpr const char* kPlannedReverse = "#d62728";  ///< planned path, reverse maneuvers
inline constexpr const char* kDrivenTruck = "#e377c2";     ///< driven truck rear axle (magenta)
inline constexpr const char* kDrivenTrailer = "#1b7a1b";   ///< driven trailer axle (dark green)
inline constexpr const char* kConnection = "#ff7f0e";      ///< closed-loop connection (4.5)
inline constexpr const char* kSteering = "#c000c0";        ///< steering angle alpha
inline constexpr const char* kBeta = "#1f77b4";            ///< truck yaw beta
inline constexpr const char* kDelta = "#d62728";           ///< trailer yaw delta
inline constexpr const char* kFinalHeading = "#17becf";    ///< final desired heading (cyan)
inline constexpr const char* kForwardBand = "#d9d9d9";     ///< time of forward maneuvers (grey)
}  // namespace run_colours

/// The picture of one `dockpilot run`, laid out as Figure 6.26: (a) the scene with the planned
/// path of each maneuver at its guidance point (5.1) -- truck rear axle forward (black), trailer
/// axle reverse (red) -- the closed-loop connection part of the first maneuver (orange, its
/// first `connection_length` [m] of truck arc length), and the driven truck rear-axle (magenta) and
/// trailer-axle (dark green) paths with the final footprints; then against time: (b) the lateral
/// error at the guidance point, forward black and reverse red; (c) the steering angle with
/// +-alpha_max; (d) the truck and trailer yaw beta (blue) and delta (red) with the final desired
/// heading (cyan). Forward maneuvers are shaded grey in the time panels, reverse ones are white.
/// Each panel is a group with id "panel-path", "panel-lateral-error", "panel-steering",
/// "panel-yaw".
std::string run_svg(const Scenario& scenario, const Plan& plan, const ExecutionResult& run,
                    double connection_length = 0.0);

}  // namespace dockpilot::io
