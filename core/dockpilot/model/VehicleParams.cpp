#include "dockpilot/model/VehicleParams.hpp"

#include <cmath>

namespace dockpilot {

double VehicleParams::max_curvature() const { return std::tan(alpha_max) / L2; }

}  // namespace dockpilot
