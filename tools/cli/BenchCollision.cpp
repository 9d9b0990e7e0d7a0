// dockpilot bench collision: throughput of the full two-level pose check and the false-positive
// rate of level 1 on the collision benchmark site (core/dockpilot/collision/CollisionBenchmarkScene: 100 m
// x 60 m at 0.1 m, 20 obstacles). Writes api/schemas/bench_collision.schema.json with --json.
// Timing uses std::chrono here at the edge; core never reads a clock.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ArgCursor.hpp"
#include "Commands.hpp"
#include "dockpilot/collision/CollisionBenchmarkScene.hpp"
#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"

namespace dockpilot::cli {
namespace {

void usage_text() {
  std::fprintf(
      stderr,
      "usage: dockpilot bench collision [--json PATH] [--poses N] [--seconds S]\n"
      "  --json PATH  write the figures as JSON (api/schemas/bench_collision.schema.json)\n"
      "  --poses N    poses compared with the exact reference (default 200000, >= 1000)\n"
      "  --seconds S  CPU time spent on each throughput figure (default 1.0, in [0.05, 60])\n");
}

struct Rate {
  double per_cpu_s = 0.0;   // checks per second of CPU time of this (single-threaded) process
  double per_wall_s = 0.0;  // checks per second of wall-clock time
};

/// One thread calling is_valid over `poses` for about `seconds` of CPU time. The CPU-time rate is
/// the per-core figure; on a shared machine the wall-clock rate also counts time the thread
/// waited for a core.
Rate throughput(const TwoLevelCollisionChecker& c, const std::vector<TruckAxleState>& poses,
                double seconds, std::size_t& valid) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::clock_t c0 = std::clock();
  std::size_t checks = 0;
  double cpu = 0.0;
  do {
    for (const TruckAxleState& s : poses) valid += c.is_valid(s) ? 1 : 0;
    checks += poses.size();
    cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  } while (cpu < seconds);
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  return {static_cast<double>(checks) / cpu, static_cast<double>(checks) / wall};
}

}  // namespace

int run_bench_collision(const std::vector<std::string>& args) {
  std::optional<std::string> json_path;
  long n_poses = 200000;
  double seconds = 1.0;
  const int rc = parse_arguments("bench collision", usage_text, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return usage_text(), false;
      if (c.is("--json"))
        json_path = c.value();
      else if (c.is("--poses"))
        n_poses = c.int_value(1000, 100'000'000);
      else if (c.is("--seconds"))
        seconds = c.number_value(0.05, 60.0);
      else
        c.reject();
    }
    return true;
  });
  if (rc >= 0) return rc;

  const Scenario scene = collision_benchmark_scene();
  const TwoLevelCollisionChecker checker(scene);
  const ExactCollisionReference reference(scene);

  // Level 1 against the exact reference. The sampled poses lie inside the workspace, so the
  // environment check reduces to the grid.
  const auto sample = collision_benchmark_poses(scene, static_cast<std::size_t>(n_poses), 3);
  long env_free = 0, false_pos = 0, false_neg = 0, level2_mismatch = 0;
  for (const TruckAxleState& s : sample) {
    const bool truth = reference.outside_workspace(s) || reference.grid_collides(s);
    const bool l1 = checker.level1_collides(s);
    env_free += truth ? 0 : 1;
    false_pos += (!truth && l1) ? 1 : 0;
    false_neg += (truth && !l1) ? 1 : 0;
    level2_mismatch += reference.static_collides(s) != checker.level2_collides(s) ? 1 : 0;
  }
  const double fp_rate = env_free > 0 ? static_cast<double>(false_pos) / env_free : 0.0;

  const auto poses = collision_benchmark_poses(scene, 1 << 16, 2);
  std::vector<TruckAxleState> free_poses;
  for (const auto& s : poses)
    if (checker.is_valid(s)) free_poses.push_back(s);
  std::size_t valid = 0, valid_free = 0;
  const Rate rate = throughput(checker, poses, seconds, valid);
  const Rate rate_free = throughput(checker, free_poses, seconds, valid_free);
  const double free_fraction = static_cast<double>(free_poses.size()) / poses.size();

  const auto& env = checker.params().environment;
  std::printf("collision benchmark: 100 m x 60 m site, 0.1 m grid (1000 x 600), %zu obstacles\n",
              scene.obstacles.size());
  std::printf(
      "cover: circle spacing %.2f m, %d end pieces, %d rectangles per circle; %d truck + "
      "%d trailer circles\n",
      env.circle_spacing, env.end_pieces, env.rects_per_circle,
      checker.environment().truck_cover().circles(),
      checker.environment().trailer_cover().circles());
  std::printf(
      "pose checks per second per core (1 thread, is_valid, both levels, CPU time): %.3g "
      "(%.1f %% of the poses free); free poses only: %.3g; wall clock: %.3g\n",
      rate.per_cpu_s, 100.0 * free_fraction, rate_free.per_cpu_s, rate.per_wall_s);
  std::printf(
      "level-1 false-positive rate: %.3f %% (%ld of %ld environment-free poses); false "
      "negatives: %ld of %zu poses; level-2 disagreements with the exact reference: %ld\n",
      100.0 * fp_rate, false_pos, env_free, false_neg, sample.size(), level2_mismatch);
  std::printf("(timings on a shared machine are noisy)\n");

  if (json_path) {
    nlohmann::json out = {{"pose_checks_per_s", rate.per_cpu_s},
                          {"pose_checks_per_s_wall", rate.per_wall_s},
                          {"free_pose_checks_per_s", rate_free.per_cpu_s},
                          {"free_pose_fraction", free_fraction},
                          {"level1_false_positive_rate", fp_rate},
                          {"level1_false_positives", false_pos},
                          {"level1_false_negatives", false_neg},
                          {"level2_disagreements", level2_mismatch},
                          {"environment_free_poses", env_free},
                          {"reference_poses", static_cast<long>(sample.size())},
                          {"threads", 1},
                          {"cover",
                           {{"circle_spacing_m", env.circle_spacing},
                            {"end_pieces", env.end_pieces},
                            {"rects_per_circle", env.rects_per_circle},
                            {"truck_circles", checker.environment().truck_cover().circles()},
                            {"trailer_circles", checker.environment().trailer_cover().circles()}}},
                          {"scene",
                           {{"width_m", 100.0},
                            {"height_m", 60.0},
                            {"resolution_m", scene.grid->resolution},
                            {"obstacles", scene.obstacles.size()}}}};
    // Write to a temporary file first so that a failure leaves nothing partial at PATH.
    const std::string tmp = *json_path + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f << out.dump(2) << "\n";
      if (!f.good()) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        std::fprintf(stderr, "dockpilot bench collision: --json: cannot write '%s'\n",
                     json_path->c_str());
        return 1;
      }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, *json_path, ec);
    if (ec) {
      std::filesystem::remove(tmp, ec);
      std::fprintf(stderr, "dockpilot bench collision: --json: cannot write '%s'\n",
                   json_path->c_str());
      return 1;
    }
  }
  // A false negative is a safety bug, not a figure.
  return false_neg == 0 && level2_mismatch == 0 ? 0 : 1;
}

}  // namespace dockpilot::cli
