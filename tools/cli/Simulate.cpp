// dockpilot simulate FILE.json [--out OUT.json] [--svg OUT.svg]
//
// Runs one closed-loop path-following simulation described by FILE.json
// (api/schemas/simulation_input.schema.json) and writes the trajectory and metrics (5.1) as JSON
// (api/schemas/simulation_output.schema.json; to stdout without --out) and, with --svg, a plot.
//
// Exit codes: 0 the run ended normally (converged or not), 2 usage or input error, 3 the run
// failed (jackknife, diverged, timeout; outputs are still written), 4 the outputs could not be
// written. On exit codes 2 and 4 no output file is created or changed.
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "dockpilot/control/ClosedLoopSimulator.hpp"
#include "io/AtomicFile.hpp"
#include "io/JsonReader.hpp"
#include "io/SimulationJson.hpp"
#include "io/SimulationSvg.hpp"

namespace dockpilot::cli {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

void print_usage() {
  std::fprintf(stderr,
               "usage: dockpilot simulate FILE.json [--out OUT.json] [--svg OUT.svg]\n"
               "  FILE.json  simulation input (api/schemas/simulation_input.schema.json)\n"
               "  --out      write the trajectory and metrics JSON here (default: stdout)\n"
               "  --svg      also write a plot: path, traces, e_lat, steering, hitch angle\n"
               "exit: 0 run ended normally, 2 bad usage/input, 3 run failed (jackknife,\n"
               "diverged, timeout), 4 cannot write outputs\n");
}

void print_summary(std::FILE* to, const io::SimulationInput& in, const SimulationResult& r) {
  const auto& m = r.metrics;
  const auto& v = in.vehicle;
  std::fprintf(to, "simulate: %s, %s at %.2f m/s on a %s path of %.1f m, dt %.3f s\n",
               io::controller_type_name(in.controller.type), io::direction_name(in.direction),
               in.speed, in.path_type.c_str(), in.path.length(), in.plant.dt);
  if (m.converged) {
    std::fprintf(to, "status: %s after %.2f s (|e_lat| < 0.1 m from t = %.2f s)\n",
                 to_string(r.status), m.duration, m.t_converge);
  } else {
    std::fprintf(to, "status: %s after %.2f s\n", to_string(r.status), m.duration);
  }
  std::fprintf(to,
               "metrics: IAE_lat %.3f m s, MAE_lat %.3f m, MO_lat %.3f m, ef_lat %.3f m, "
               "ef_beta %.2f deg, ef_delta %.2f deg, e_ss %.4f m\n",
               m.iae_lat, m.mae_lat, m.mo_lat, m.ef_lat, m.ef_beta * kDeg, m.ef_delta * kDeg,
               m.ess_lat);
  std::fprintf(to,
               "limits: max |gamma| %.1f deg (bound %.1f), max |steering| %.3f rad (bound "
               "%.3f), max |steering rate| %.3f rad/s (bound %.3f)\n",
               m.max_abs_gamma * kDeg, v.gamma_max * kDeg, m.max_abs_steering, v.alpha_max,
               m.max_abs_steering_rate, v.alpha_rate_max);
  const bool failed = r.status == RunStatus::Jackknife || r.status == RunStatus::Diverged ||
                      r.status == RunStatus::Timeout;
  std::fprintf(to,
               "parking success (5.1: ef_lat < 0.1 m, ef_beta/ef_delta < 3 deg, MO_lat < 0.4 "
               "m, MAE_lat < 0.1 m): %s\n",
               !failed && m.parking_success() ? "yes" : "no");
}

}  // namespace

int run_simulate(const std::vector<std::string>& args) {
  std::string input, out_json, out_svg;
  const int rc = parse_arguments("simulate", print_usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return print_usage(), false;
      if (c.is("--out"))
        out_json = c.value();
      else if (c.is("--svg"))
        out_svg = c.value();
      else
        c.positional(input);
    }
    if (input.empty()) throw std::invalid_argument("no input file");
    if (!out_json.empty() && out_json == out_svg)
      throw std::invalid_argument("--out and --svg name the same file");
    return true;
  });
  if (rc >= 0) return rc;

  io::SimulationInput in;
  try {
    in = io::load_simulation_input(input);
  } catch (const ValidationError& e) {
    std::fprintf(stderr, "dockpilot simulate: %s: %s\n", input.c_str(), e.what());
    return 2;
  }

  SimulationResult result;
  try {
    auto controller = io::make_controller(in);
    const ClosedLoopSimulator sim(in.vehicle, io::simulation_options(in));
    result =
        sim.run(*controller, in.path, to_truck_axle(in.initial, in.vehicle), in.initial_steering);
  } catch (const std::invalid_argument& e) {
    // The parser validates everything the core checks; reaching this is a gap in validation,
    // still reported as bad input rather than a crash.
    std::fprintf(stderr, "dockpilot simulate: %s: rejected by the simulator: %s\n", input.c_str(),
                 e.what());
    return 2;
  }

  const std::string json_text = io::simulation_output_json(in, result).dump(1) + "\n";
  std::vector<std::pair<std::string, std::string>> files;
  if (!out_json.empty()) files.emplace_back(out_json, json_text);
  if (!out_svg.empty()) files.emplace_back(out_svg, io::simulation_svg(in, result));
  try {
    io::write_files_atomically(files);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot simulate: %s\n", e.what());
    return 4;
  }

  std::FILE* summary = out_json.empty() ? stderr : stdout;
  if (out_json.empty()) std::fwrite(json_text.data(), 1, json_text.size(), stdout);
  print_summary(summary, in, result);
  for (const auto& f : files) std::fprintf(summary, "wrote %s\n", f.first.c_str());

  const bool failed = result.status == RunStatus::Jackknife ||
                      result.status == RunStatus::Diverged || result.status == RunStatus::Timeout;
  return failed ? 3 : 0;
}

}  // namespace dockpilot::cli
