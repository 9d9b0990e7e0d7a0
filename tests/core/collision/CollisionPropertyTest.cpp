// Property test: the two-level checker against the brute-force exact reference over >= 100 000
// random poses in random scenes (fixed seeds). Zero false negatives on every level; level 2 and
// the workspace bounds exact; the level-1 false-positive rate printed and bounded.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "RandomScene.hpp"
#include "dockpilot/collision/ExactCollisionReference.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"

namespace dockpilot {
namespace {

TEST(CollisionProperty, NoFalseNegativesAndFewLevel1FalsePositivesOver100kPoses) {
  constexpr int kScenes = 20;
  constexpr int kPosesPerScene = 5000;
  long poses = 0, env_free = 0, level1_false_pos = 0, grid_hits = 0, static_hits = 0,
       dynamic_hits = 0;
  long fn_workspace = 0, fn_grid = 0, fn_static = 0, fn_dynamic = 0, fn_full = 0;
  long mismatch_workspace = 0, fp_static = 0, fp_dynamic = 0;
  for (int k = 0; k < kScenes; ++k) {
    const Scenario sc = testing::random_scene(1000 + k);
    const TwoLevelCollisionChecker checker(sc);  // default cover
    const ExactCollisionReference ref(sc);
    std::mt19937_64 rng(77 + k);
    std::uniform_real_distribution<double> time(-2.0, 15.0);
    long scene_free = 0, scene_fp = 0;
    for (int i = 0; i < kPosesPerScene; ++i) {
      const TruckAxleState s = testing::random_pose(rng, sc);
      const double t = time(rng);
      const BodyRects b = checker.footprints(s);
      ++poses;

      const bool ref_ws = ref.outside_workspace(s);
      const bool ref_grid = ref.grid_collides(s);
      const bool ref_static = ref.static_collides(s);
      const bool ref_dyn = ref.dynamic_collides(s, t);
      const bool ws = checker.environment().outside_workspace(b);
      const bool grid = checker.environment().grid_collides(b);
      const bool stat = checker.level2_collides(s);
      const bool dyn = checker.dynamic_collides(s, t);

      mismatch_workspace += ws != ref_ws;
      fn_workspace += ref_ws && !ws;
      fn_grid += ref_grid && !grid;
      fn_static += ref_static && !stat;
      fp_static += stat && !ref_static;
      fn_dynamic += ref_dyn && !dyn;
      fp_dynamic += dyn && !ref_dyn;
      grid_hits += ref_grid;
      static_hits += ref_static;
      dynamic_hits += ref_dyn;
      if (!ref_grid && !ref_ws) {
        ++scene_free;
        scene_fp += grid || ws;
      }
      // The whole interface: a colliding pose is never valid.
      const bool ref_any = ref_ws || ref_grid || ref_static;
      fn_full += ref_any && checker.is_valid(s);
      fn_full += (ref_any || ref_dyn) && checker.is_valid_at(s, t);
      // level1_collides is the workspace plus the grid.
      EXPECT_EQ(checker.level1_collides(s), ws || grid);
    }
    env_free += scene_free;
    level1_false_pos += scene_fp;
    std::printf(
        "scene %2d: res %.2f m, level-1 false positives %5.2f %% of %ld environment-free poses\n",
        k, sc.grid->resolution, 100.0 * scene_fp / std::max(1L, scene_free), scene_free);
  }
  const double fp_rate = static_cast<double>(level1_false_pos) / static_cast<double>(env_free);
  std::printf(
      "poses %ld: grid hits %ld, static hits %ld, dynamic hits %ld; false negatives: workspace %ld "
      "grid %ld static %ld dynamic %ld full %ld; level-1 false-positive rate %.3f %% (%ld of %ld "
      "environment-free poses)\n",
      poses, grid_hits, static_hits, dynamic_hits, fn_workspace, fn_grid, fn_static, fn_dynamic,
      fn_full, 100.0 * fp_rate, level1_false_pos, env_free);
  ASSERT_GE(poses, 100000);
  // The scenes must exercise every level, or the zero counts below prove nothing.
  EXPECT_GT(grid_hits, poses / 20);
  EXPECT_GT(static_hits, poses / 50);
  EXPECT_GT(dynamic_hits, poses / 100);
  EXPECT_EQ(fn_workspace, 0);
  EXPECT_EQ(fn_grid, 0);
  EXPECT_EQ(fn_static, 0);
  EXPECT_EQ(fn_dynamic, 0);
  EXPECT_EQ(fn_full, 0);
  // The bounds test and level 2 are exact, not just conservative.
  EXPECT_EQ(mismatch_workspace, 0);
  EXPECT_EQ(fp_static, 0);
  EXPECT_EQ(fp_dynamic, 0);
  // Default cover (0.5 m spacing, 4 end pieces, 3 rectangles per circle): 3.3 % on these dense
  // scenes (45 % of the poses hit the grid); a coarser cover (1 m, no end slabs) gives 7.7 %.
  EXPECT_LT(fp_rate, 0.04);
}


// is_motion_valid's one grown check of the middle pose answers only when it is free, and then
// every sub-step is free: over random short motions (the planners' steps and longer) in random
// static scenes the answer equals the sub-step by sub-step one, and both branches are taken.
TEST(CollisionProperty, MotionCheckEqualsTheStepwiseCheckOver100kMotions) {
  long motions = 0, valid = 0, mismatches = 0, colliding = 0;
  for (int k = 0; k < 20; ++k) {
    const Scenario sc = testing::random_scene(2000 + k, 14, 0);
    const TwoLevelCollisionChecker checker(sc);
    std::mt19937_64 rng(500 + k);
    std::uniform_real_distribution<double> step(-1.5, 1.5), turn(-0.12, 0.12);
    for (int i = 0; i < 5000; ++i) {
      // Motions from free poses, as the planners' are.
      TruckAxleState a = testing::random_pose(rng, sc);
      for (int tries = 0; tries < 50 && !checker.is_valid(a); ++tries)
        a = testing::random_pose(rng, sc);
      const TruckAxleState b{a.beta + turn(rng), a.delta + turn(rng), a.x + step(rng),
                             a.y + step(rng)};
      const bool fast = checker.is_motion_valid(a, 0.0, b, 0.0);
      const bool stepwise = checker.is_motion_valid_stepwise(a, 0.0, b, 0.0);
      ++motions;
      valid += stepwise;
      colliding += !stepwise;
      mismatches += fast != stepwise;
    }
  }
  std::printf("motions %ld: valid %ld, colliding %ld, mismatches %ld\n", motions, valid, colliding,
              mismatches);
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(valid, motions / 10);
  EXPECT_GT(colliding, motions / 10);
}

}  // namespace
}  // namespace dockpilot
