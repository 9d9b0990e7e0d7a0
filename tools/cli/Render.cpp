// dockpilot render SCENARIO.json [--out FILE.svg]: draws a scene so that a person can look at it.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--out" || a == "--scale") {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "dockpilot render: %s needs a value\n", a.c_str());
        return 2;
      }
      const std::string v = args[++i];
      if (a == "--out") {
        out = v;
      } else {
        try {
          std::size_t used = 0;
          opt.px_per_m = std::stod(v, &used);
          if (used != v.size() || !(opt.px_per_m > 0.0) || opt.px_per_m > 1000.0) throw 0;
        } catch (...) {
          std::fprintf(stderr, "dockpilot render: --scale: must be a number in (0, 1000]\n");
          return 2;
        }
      }
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "dockpilot render: unknown option '%s'\n", a.c_str());
      usage();
      return 2;
    } else if (in.empty()) {
      in = a;
    } else {
      std::fprintf(stderr, "dockpilot render: only one scenario file, got '%s' too\n", a.c_str());
      return 2;
    }
  }
  if (in.empty()) {
    usage();
    return 2;
  }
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
