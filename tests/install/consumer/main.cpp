// Links the installed dockpilot::core and calls into it; prints the wrapped angle.
#include <cmath>
#include <cstdio>

#include "dockpilot/model/TruckTrailerState.hpp"

int main() {
  const double a = dockpilot::wrap_angle(7.0);  // 7 - 2 pi
  std::printf("wrap_angle(7) = %.4f\n", a);
  return std::abs(a - (7.0 - 2.0 * M_PI)) < 1e-9 ? 0 : 1;
}
