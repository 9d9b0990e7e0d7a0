// Built instead of OmplControlPeer.cpp when DOCKPILOT_WITH_OMPL is OFF: the CLI keeps one code
// path, and the OMPL rows of the planning benchmark are refused with the reason.
#include <stdexcept>

#include "OmplControlPeer.hpp"

namespace dockpilot {

bool ompl_peers_available() { return false; }

void seed_ompl(std::uint64_t) {}

ClRrtResult solve_with_ompl(OmplPeerKind, const VehicleParams&, const ClRrtProblem&,
                            const StateValidityChecker&, const StopCondition&,
                            const OmplPeerParams&) {
  throw std::runtime_error("the OMPL peers are not built (configured with DOCKPILOT_WITH_OMPL=OFF)");
}

}  // namespace dockpilot
