#include "Commands.hpp"

namespace dockpilot::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"render", "draw a scenario as SVG (workspace, obstacles, slots, vehicle)", run_render},
  };
  return table;
}

}  // namespace dockpilot::cli
