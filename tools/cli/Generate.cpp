// dockpilot generate: the parking test-case generation tool (thesis 6.1.3).
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "io/AtomicFile.hpp"
#include "io/ScenarioCertificate.hpp"
#include "io/ScenarioJson.hpp"
#include "dockpilot/scene/ScenarioGenerator.hpp"

namespace dockpilot::cli {

namespace {

void usage() {
  std::fprintf(
      stderr,
      "usage: dockpilot generate --layout docking|construction|maze|standard|hard --seed N\n"
      "                          [--count K] --out DIR\n"
      "  writes DIR/<layout>_s<seed>_p<pose>_e<env>_c<slot choice>.json; the same seed\n"
      "  gives byte-identical files. --count K: the first K cases of the family\n"
      "  (default: 5 poses x 8-12 environments x 3 slot choices). --layout standard:\n"
      "  the 141-case benchmark set (120 docking, 12 construction site, 9 maze).\n"
      "  --layout hard: the hard set (tests/data/scenarios/hard/README.md); every\n"
      "  feasible scene is certified by a planned reference path that passes the exact\n"
      "  check, written to DIR/certificates/<case>.json.\n");
}

}  // namespace

int run_generate(const std::vector<std::string>& args) {
  std::string layout, out;
  std::uint64_t seed = 0, count = 0;
  bool have_seed = false, have_count = false;
  const std::map<std::string, Layout> layouts = {{"docking", Layout::Docking},
                                                 {"construction", Layout::ConstructionSite},
                                                 {"maze", Layout::Maze}};
  const int rc = parse_arguments("generate", usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return usage(), false;
      if (c.is("--layout")) {
        layout = c.value();
      } else if (c.is("--out")) {
        out = c.value();
      } else if (c.is("--seed")) {
        seed = c.unsigned_value();
        have_seed = true;
      } else if (c.is("--count")) {
        count = static_cast<std::uint64_t>(c.int_value(1, 100000));
        have_count = true;
      } else {
        c.reject();
      }
    }
    if (layout != "standard" && layout != "hard" && !layouts.count(layout))
      throw std::invalid_argument(
          "--layout: must be docking, construction, maze, standard or hard");
    if (!have_seed) throw std::invalid_argument("--seed: missing (the set must be reproducible)");
    if (out.empty()) throw std::invalid_argument("--out: missing");
    if ((layout == "standard" || layout == "hard") && have_count)
      throw std::invalid_argument("--count: not used with --layout " + layout);
    return true;
  });
  if (rc >= 0) return rc;

  std::vector<GeneratedCase> cases;
  std::map<std::string, io::Certificate> certificates;
  try {
    if (layout == "standard") {
      cases = ScenarioGenerator::standard_set(seed);
    } else if (layout == "hard") {
      cases = ScenarioGenerator::hard_set(seed);
      for (auto& c : cases) {
        if (!c.scenario.expected || !c.scenario.expected->feasible) continue;
        const auto cert = io::certify_scenario(c.scenario);
        c.scenario.expected->certified = cert.has_value();
        std::fprintf(
            stderr, "%s: %s\n", c.name.c_str(),
            cert ? ("certified by " + cert->planner + " seed " + std::to_string(cert->seed)).c_str()
                 : "NOT certified");
        if (cert) certificates.emplace(c.name, *cert);
      }
    } else {
      cases = ScenarioGenerator().generate(layouts.at(layout), seed, static_cast<int>(count));
    }
    for (const auto& c : cases) validate_scenario(c.scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot generate: %s\n", e.what());
    return 1;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    std::fprintf(stderr, "dockpilot generate: --out: cannot create directory '%s'\n", out.c_str());
    return 1;
  }
  std::map<Layout, int> per_layout;
  try {
    for (const auto& c : cases) {
      save_scenario_file(c.scenario, std::filesystem::path(out) / (c.name + ".json"));
      ++per_layout[c.scenario.layout];
    }
    if (!certificates.empty()) {
      const std::filesystem::path dir = std::filesystem::path(out) / "certificates";
      std::filesystem::create_directories(dir);
      for (const auto& [name, cert] : certificates)
        io::write_file_atomically((dir / (name + ".json")).string(),
                                  json_to_stable_string(io::certificate_to_json(cert, name)));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dockpilot generate: %s\n", e.what());
    return 1;
  }
  std::printf("wrote %zu cases to %s:", cases.size(), out.c_str());
  if (layout == "hard") std::printf(" (%zu certificates)", certificates.size());
  for (const auto& [l, n] : per_layout) std::printf(" %s %d", layout_name(l), n);
  std::printf("\n");
  return 0;
}

}  // namespace dockpilot::cli
