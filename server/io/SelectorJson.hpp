#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "dockpilot/planning/AlgorithmSelector.hpp"

namespace dockpilot::io {

/// SelectorModel <-> JSON (data/selector_v1.json, api/schemas/selector.schema.json).
nlohmann::json selector_to_json(const SelectorModel& m, const nlohmann::json& provenance = {});
/// Throws std::invalid_argument naming the JSON pointer and the reason.
SelectorModel selector_from_json(const nlohmann::json& j);
/// Reads and parses a selector file; errors name the file and the pointer.
SelectorModel load_selector_file(const std::filesystem::path& path);
/// The repository's calibrated selector: $DOCKPILOT_SELECTOR if set, else data/selector_v1.json
/// in data_dir() (the source tree of a build tree, or an installed prefix's share/dockpilot).
std::filesystem::path default_selector_path();

}  // namespace dockpilot::io
