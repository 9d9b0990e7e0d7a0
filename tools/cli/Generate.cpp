// dockpilot generate: the parking test-case generation tool (thesis 6.1.3).
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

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

bool parse_u64(const std::string& s, std::uint64_t& v) {
  if (s.empty() || s.size() > 19) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  v = std::stoull(s);
  return true;
}

}  // namespace

int run_generate(const std::vector<std::string>& args) {
  std::string layout, out;
  std::uint64_t seed = 0, count = 0;
  bool have_seed = false, have_count = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    }
    if (a != "--layout" && a != "--seed" && a != "--count" && a != "--out") {
      std::fprintf(stderr, "dockpilot generate: unknown argument '%s'\n", a.c_str());
      usage();
      return 2;
    }
    if (i + 1 >= args.size()) {
      std::fprintf(stderr, "dockpilot generate: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string v = args[++i];
    if (a == "--layout") {
      layout = v;
    } else if (a == "--out") {
      out = v;
    } else if (a == "--seed") {
      if (!parse_u64(v, seed)) {
        std::fprintf(stderr, "dockpilot generate: --seed: must be a non-negative integer\n");
        return 2;
      }
      have_seed = true;
    } else {
      if (!parse_u64(v, count) || count == 0 || count > 100000) {
        std::fprintf(stderr, "dockpilot generate: --count: must be an integer in 1..100000\n");
        return 2;
      }
      have_count = true;
    }
  }
  const std::map<std::string, Layout> layouts = {{"docking", Layout::Docking},
                                                 {"construction", Layout::ConstructionSite},
                                                 {"maze", Layout::Maze}};
  const bool fixed_set = layout == "standard" || layout == "hard";
  if (!fixed_set && !layouts.count(layout)) {
    std::fprintf(
        stderr,
        "dockpilot generate: --layout: must be docking, construction, maze, standard or hard\n");
    return 2;
  }
  if (!have_seed) {
    std::fprintf(stderr, "dockpilot generate: --seed: missing (the set must be reproducible)\n");
    return 2;
  }
  if (out.empty()) {
    std::fprintf(stderr, "dockpilot generate: --out: missing\n");
    return 2;
  }
  if (fixed_set && have_count) {
    std::fprintf(stderr, "dockpilot generate: --count: not used with --layout %s\n",
                 layout.c_str());
    return 2;
  }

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
