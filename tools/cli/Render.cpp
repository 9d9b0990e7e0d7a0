// dockpilot render SCENARIO.json [--out FILE.svg]: draws a scene so that a person can look at it.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "io/ScenarioJson.hpp"
#include "io/SceneSvg.hpp"

namespace dockpilot::cli {

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: dockpilot render SCENARIO.json [--out FILE.svg] [--scale PX_PER_M]\n"
               "  writes an SVG of the scene (default: SCENARIO.svg next to the input)\n");
}

}  // namespace

int run_render(const std::vector<std::string>& args) {
  std::string in, out;
  SceneSvgOptions opt;
  const int rc = parse_arguments("render", usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return usage(), false;
      if (c.is("--out")) {
        out = c.value();
      } else if (c.is("--scale")) {
        opt.px_per_m = c.positive_value();
        if (opt.px_per_m > 1000.0)
          throw std::invalid_argument("--scale: must be a number in (0, 1000]");
      } else {
        c.positional(in);
      }
    }
    if (in.empty()) throw std::invalid_argument("SCENARIO.json is required");
    return true;
  });
  if (rc >= 0) return rc;
  if (out.empty()) out = std::filesystem::path(in).replace_extension(".svg").string();
  Scenario s;
  try {
    s = load_scenario_file(in);
  } catch (const ValidationError& e) {
    std::fprintf(stderr, "dockpilot render: %s: %s\n", in.c_str(), e.what());
    return 1;
  }
  const std::string text = scene_svg(s, opt);
  const std::filesystem::path tmp = out + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      std::fprintf(stderr, "dockpilot render: cannot write '%s'\n", out.c_str());
      return 1;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    std::fprintf(stderr, "dockpilot render: cannot write '%s'\n", out.c_str());
    return 1;
  }
  std::printf("%s\n", out.c_str());
  return 0;
}

}  // namespace dockpilot::cli
