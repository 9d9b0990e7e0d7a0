#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/OnlineReplanner.hpp"

namespace dockpilot::server {

/// The objects of a POST /api/v1/dynamic-objects body that passed dynamic_objects.schema.json,
/// as the replanner takes them (defined in DynamicObjectRoutes.cpp). Throws ApiError 422 naming the
/// field for what the schema cannot check (duplicate ids, prediction times not increasing).
std::vector<PushedObject> pushed_objects(const nlohmann::json& objs);

}  // namespace dockpilot::server
