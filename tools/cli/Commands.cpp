#include "Commands.hpp"

namespace dockpilot::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {};
  return table;
}

}  // namespace dockpilot::cli
