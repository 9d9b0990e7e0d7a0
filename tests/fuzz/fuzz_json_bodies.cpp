// Every JSON body reader of the daemon, as the handlers chain them: parse_json_body, the
// body's JSON Schema (SchemaValidator), then the reader. The first byte picks the body kind.
// Contract: ApiError (400/422) for request bodies, ValidationError from io's scenario
// reader, ConfigError from the configuration loader; anything else is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../server/DaemonTestConfig.hpp"
#include "FuzzSupport.hpp"
#include "daemon/Config.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/PushedObjects.hpp"
#include "daemon/ScenarioView.hpp"
#include "daemon/SchemaValidator.hpp"
#include "daemon/VehicleJson.hpp"
#include "io/ScenarioJson.hpp"

using namespace dockpilot;
using namespace dockpilot::server;
using nlohmann::json;

namespace {

enum Kind : std::uint8_t { kScenario, kPlanRequest, kRunRequest, kVehicle, kDynamic, kConfig };
constexpr int kKinds = 6;

const SchemaValidator& schemas() {
  static SchemaValidator v(
      std::string(DOCKPILOT_SOURCE_DIR) + "/api/schemas",
      {"plan_request", "run_request", "vehicle", "dynamic_objects", "scenario"});
  return v;
}

const VehicleParams& daemon_vehicle() {
  static VehicleParams v = vehicle_from_json(test::config_json("/tmp")["vehicle"], "/vehicle");
  return v;
}

// The configuration file: load_config reads it from disk, relative paths against its directory.
const std::string& config_path() {
  static test::TempDir dir;
  static std::string p = (dir.path / "config.json").string();
  return p;
}

void read_body(Kind kind, const std::string& text) {
  if (kind == kConfig) {
    std::ofstream(config_path(), std::ios::binary | std::ios::trunc) << text;
    try {
      (void)load_config({"--config", config_path()});
    } catch (const ConfigError&) {
    }
    return;
  }
  const json body = parse_json_body(text);
  switch (kind) {
    case kScenario:
      // POST/PUT /api/v1/scenarios: io's reader validates completely by itself (its contract),
      // so it also gets the documents the schema would refuse.
      try {
        ScenarioReadOptions opt;
        opt.allow_image_files = false;
        (void)scenario_from_json(body, opt);
      } catch (const ValidationError&) {
      }
      schemas().validate("scenario", body);
      check_scenario_fields(body, daemon_vehicle());
      break;
    case kPlanRequest: {
      // POST /api/v1/plans up to the planner (PlanRoutes.cpp; the store lookup of scenario_id and
      // the planner name are the Router target's).
      schemas().validate("plan_request", body);
      if (!body.contains("scenario_id")) {
        schemas().validate("scenario", body.at("scenario"));
        ScenarioView view = scenario_view(body.at("scenario"), daemon_vehicle(), "/scenario");
        if (body.contains("start"))
          (void)trailer_state_from_json(body["start"], "/start", view.scene.vehicle);
        (void)view.slot(body.value("slot", view.scene.target_slot));
      }
      (void)body.value("planner", std::string("cascade"));
      (void)body.value("budget_s", 5.0);
      (void)body.value("seed", std::uint64_t{1});
      (void)body.value("tree", false);
      break;
    }
    case kRunRequest:
      schemas().validate("run_request", body);
      (void)body.at("plan_id").get<std::string>();
      break;
    case kVehicle:
      // vehicle_from_json checks every field itself: also without the schema in front.
      try {
        (void)vehicle_from_json(body, "");
      } catch (const ApiError&) {
      }
      schemas().validate("vehicle", body);
      (void)vehicle_from_json(body, "");
      break;
    case kDynamic:
      schemas().validate("dynamic_objects", body);
      (void)pushed_objects(body.at("objects"));
      break;
    default:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto kind = static_cast<Kind>(data[0] % kKinds);
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    read_body(kind, text);
  } catch (const ApiError&) {
  } catch (const std::exception& e) {
    dockpilot::fuzz::unexpected("json body", e);
  } catch (...) {
    dockpilot::fuzz::unexpected("json body");
  }
  return 0;
}
