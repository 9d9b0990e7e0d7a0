#pragma once
// Certificates of the hard set (tests/data/scenarios/hard/certificates): a reference path per
// feasible scene, found by the project's planners and checked sample by sample against the exact
// collision reference and the vehicle limits. Deterministic: the planners run without a
// stop condition (their iteration budgets bound them), so a seed gives the same path on every run.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "dockpilot/path/ReferencePath.hpp"
#include "dockpilot/scene/Scenario.hpp"

namespace dockpilot::io {

/// One sample: the truck rear axle pose [m, rad], trailer yaw [rad] and road-wheel steering
/// angle [rad], rounded to 1e-6 (the check runs on the stored values).
struct CertificateSample {
  double x = 0.0, y = 0.0, beta = 0.0, delta = 0.0, steering = 0.0;
};

struct CertificateManeuver {
  Direction direction = Direction::Forward;
  std::vector<CertificateSample> samples;
};

struct Certificate {
  std::string planner;     ///< "cascade", "clrrt" (io::make_planner) or kTightClRrt
  std::uint64_t seed = 0;  ///< the PlanningRequest seed that found it
  std::vector<CertificateManeuver> maneuvers;

  /// [m] truck rear axle path length.
  double length() const;
};

/// Tolerances of the check: start and end within 5 cm and 0.02 rad (truck and trailer yaw),
/// maneuver junctions within the same, samples at most 0.5 m apart (so that "every sample"
/// covers the path), limits with 1e-9 rad slack for rounding.
struct CertificateCheck {
  bool ok = false;
  std::string reason;        ///< the first failure, empty when ok
  double start_error = 0.0;  ///< [m] truck rear axle to the scene's start
  double end_error = 0.0;    ///< [m] trailer axle to the slot pose
};

/// Checks every sample with ExactCollisionReference::exact_collides (truck-axle state), the
/// steering bound alpha_max and the hitch bound gamma_max, and the start, end and junctions.
CertificateCheck check_certificate(const Scenario& s, const Certificate& c);

/// Which planners and seeds certification tries, in order; the first path that passes wins.
/// Planner name of the tightened CL-RRT certification falls back to (see tight_params in the .cpp).
inline constexpr const char* kTightClRrt = "clrrt_tight";

struct CertifyOptions {
  std::vector<std::string> planners{"cascade", "clrrt", kTightClRrt};
  int seeds = 8;  ///< seeds 1..seeds per planner
};

/// Plans (io::make_planner, no time budget: deterministic), post-processes (PlanPostProcessor::process
/// from the scene's start) and checks; nullopt when no planner and seed gave a passing path.
std::optional<Certificate> certify_scenario(const Scenario& s, const CertifyOptions& o = {});

nlohmann::json certificate_to_json(const Certificate& c, const std::string& case_name);
/// Throws ValidationError naming the field.
Certificate certificate_from_json(const nlohmann::json& j);

}  // namespace dockpilot::io
