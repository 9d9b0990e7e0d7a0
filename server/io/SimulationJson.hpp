#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "dockpilot/control/ClosedLoopSimulator.hpp"
#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"
#include "io/JsonReader.hpp"
#include "dockpilot/model/PlantModel.hpp"
#include "dockpilot/model/TruckTrailerState.hpp"
#include "dockpilot/model/VehicleParams.hpp"
#include "dockpilot/path/ReferencePath.hpp"

namespace dockpilot::io {

/// Which closed-loop controller drives the run.
enum class ControllerType {
  ForwardPurePursuit,    ///< "forward_pure_pursuit": adaptive pure pursuit (5.2)-(5.5)
  ReversePurePursuitLq,  ///< "reverse_pure_pursuit_lq": reverse PP cascaded with LQ (5.7)-(5.15)
};

const char* controller_type_name(ControllerType t);
const char* direction_name(Direction d);

/// The controller and its parameters; the set of the other direction is unused. Defaults are
/// the core parameter structs' (Table 5.2).
struct ControllerSpec {
  ControllerType type = ControllerType::ReversePurePursuitLq;
  ForwardPurePursuitParams forward;
  ReversePurePursuitLqParams reverse;
};

/// When a run ends (besides a jackknife, |gamma| > gamma_max, which always ends it as a failure).
struct StopConditions {
  double duration = 0.0;            ///< [s] simulated time limit, required
  bool at_path_end = true;          ///< stop once the guidance point passes the path end
  double max_lateral_error = 20.0;  ///< [m] stop as diverged beyond this |e_lat|
};

/// Output sampling of the trajectory and the plot.
struct OutputOptions {
  double sample_period = 0.05;  ///< [s] trajectory row spacing (rounded to whole plant steps)
  int footprints = 6;           ///< footprint snapshots drawn along the way in the SVG
};

/// Everything `dockpilot simulate` needs, validated.
struct SimulationInput {
  VehicleParams vehicle;
  Direction direction = Direction::Reverse;
  ReferencePath path;             ///< reference of the guidance point (5.1)
  std::string path_type;          ///< "samples", "straight", "arc", ... (echoed in the output)
  TrailerAxleState initial;       ///< P = [beta, delta, x, y]
  double initial_steering = 0.0;  ///< [rad]
  ControllerSpec controller;
  double speed = 0.0;  ///< [m/s], < 0 in reverse
  StopConditions stop;
  PlantOptions plant;
  OutputOptions output;
};

/// Validates a parsed simulate input (schema: api/schemas/simulation_input.schema.json) and
/// builds the reference path and initial state. Throws ValidationError naming the field (JSON pointer)
/// and the reason for anything missing, mistyped, non-finite, out of range, unknown or
/// inconsistent (e.g. a positive speed in reverse).
SimulationInput parse_simulation_input(const nlohmann::json& doc);

/// parse_simulation_input(read_json_file(path)).
SimulationInput load_simulation_input(const std::string& path);

/// The controller the input asks for (a fresh instance).
std::unique_ptr<PathFollowingController> make_controller(const SimulationInput& in);

/// The simulator options of the input (trajectory kept every round(sample_period / dt) steps).
SimulationOptions simulation_options(const SimulationInput& in);

/// The simulate output document (schema: api/schemas/simulation_output.schema.json): status,
/// metrics (5.1), limits, a decimated copy of the path and the trajectory as columns.
nlohmann::json simulation_output_json(const SimulationInput& in, const SimulationResult& result);

}  // namespace dockpilot::io
