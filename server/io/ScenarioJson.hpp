#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "io/ValidationError.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot {

/// Scenario documents: the JSON form of core/dockpilot/scene/Scenario.hpp described by
/// api/schemas/scenario.schema.json (SI units, radians, world frame ENU, yaw CCW from +x).
///
/// Errors: every reader throws ValidationError {pointer, reason} on the first problem, naming
/// the JSON pointer of the offending value (missing field, wrong type, non-finite number,
/// unknown field, zero-size grid, cell count mismatch, slot outside the workspace,
/// self-intersecting or clockwise polygon, non-increasing prediction times, unknown obstacle
/// type, unknown target slot, negative size, ...). Nothing partial is ever returned.

/// Options of the readers.
struct ScenarioReadOptions {
  /// Directory against which a relative `occupancy.image` (PGM map) is resolved.
  std::filesystem::path base_dir = ".";
  /// When false an `occupancy.image` reference is an error (for documents from the network).
  bool allow_image_files = true;
};

/// JSON -> Scenario with complete validation (syntax of the document against the schema's
/// rules, then the semantic checks of validate_scenario()).
Scenario scenario_from_json(const nlohmann::json& doc, const ScenarioReadOptions& opt = {});

/// Semantic validation of an in-memory scene (also run by scenario_from_json); pointers name the
/// place the value has in the JSON form, e.g. "/slots/2/pose". Throws ValidationError.
void validate_scenario(const Scenario& s);

/// Scenario -> JSON. Always writes every field (defaults included) and the grid inline as
/// `cells_rle`, so that scenario_from_json(scenario_to_json(s)) == s exactly and the text of
/// scenario_to_string() of a re-read file is byte-identical. A PGM map reference is not kept:
/// the grid it produced is written inline.
nlohmann::json scenario_to_json(const Scenario& s);

/// Stable text form: keys sorted, 2-space indent, arrays of numbers on one line, trailing "\n".
std::string scenario_to_string(const Scenario& s);

/// Same layout for any JSON value (used by scenario_to_string()).
std::string json_to_stable_string(const nlohmann::json& j);

/// Reads and validates a scenario file; a relative PGM map is read relative to the file's
/// directory. Unreadable file or bad JSON syntax: ValidationError with pointer "".
Scenario load_scenario_file(const std::filesystem::path& file);

/// Writes scenario_to_string(s) atomically (temporary file + rename): nothing partial on
/// failure. Throws std::runtime_error when the file cannot be written.
void save_scenario_file(const Scenario& s, const std::filesystem::path& file);

/// Names used in the documents.
const char* obstacle_type_name(ObstacleType t);
const char* layout_name(Layout l);

}  // namespace dockpilot
