#include "dockpilot/planning/ClRrtSearch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "PlanningTestScenes.hpp"
#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"

namespace dockpilot {
namespace {

using testing_scenes::dock_scene;

TEST(ClRrtSearch, RemoveSubtreeTakesEveryDescendantAndKeepsTheRestConnected) {
  const Scenario sc = dock_scene();
  const TwoLevelCollisionChecker chk(sc);
  ClRrtSearch search(sc.vehicle, ClRrtParams{}, make_clrrt_problem(sc), chk, 11);
  search.reset_tree();
  for (int i = 0; i < 400; ++i) search.expand();
  const auto& nodes = search.nodes();
  ASSERT_GT(search.alive_count(), 30);
  // The child of the root with the largest subtree.
  auto subtree = [&](int id) {
    std::vector<int> out, stack{id};
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      out.push_back(n);
      for (int c : nodes[static_cast<std::size_t>(n)].children) stack.push_back(c);
    }
    return out;
  };
  int pick = -1;
  std::size_t size = 0;
  for (int c : nodes[0].children)
    if (subtree(c).size() > size) {
      size = subtree(c).size();
      pick = c;
    }
  ASSERT_GT(size, 2u);
  const std::vector<int> doomed = subtree(pick);
  const int before = search.alive_count();
  EXPECT_EQ(search.remove_subtree(pick), static_cast<int>(doomed.size()));
  EXPECT_EQ(search.alive_count(), before - static_cast<int>(doomed.size()));
  for (int id : doomed) EXPECT_FALSE(nodes[static_cast<std::size_t>(id)].alive);
  int alive = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!nodes[i].alive) continue;
    ++alive;
    if (i > 0) {
      EXPECT_TRUE(nodes[static_cast<std::size_t>(nodes[i].parent)].alive);
    }
  }
  EXPECT_EQ(alive, search.alive_count());
  EXPECT_EQ(search.remove_subtree(0), 0);  // the root stays
  // Growth goes on from the remaining tree only.
  for (int i = 0; i < 100; ++i) {
    const int id = search.expand();
    if (id >= 0) {
      EXPECT_TRUE(
          nodes[static_cast<std::size_t>(nodes[static_cast<std::size_t>(id)].parent)].alive);
    }
  }
}

}  // namespace
}  // namespace dockpilot

namespace dockpilot {
namespace {

// A sample nearly behind a node gives a pure-pursuit arc of tiny curvature and enormous length
// (d theta / sin theta); the guide a branch is simulated along stays bounded (a branch drives
// at most max_branch_length of it), not a polyline of millions of samples.
TEST(ClRrtSearch, BranchGuidesStayShorterThanOneKilometre) {
  const Scenario sc = testing_scenes::dock_scene();
  const TwoLevelCollisionChecker chk(sc);
  double longest = 0.0;
  // Without the cut, seed 23 grows a branch along a 13.8 km guide.
  for (std::uint64_t seed = 20; seed <= 25; ++seed) {
    ClRrtSearch search(sc.vehicle, ClRrtParams{}, make_clrrt_problem(sc), chk, seed);
    search.reset_tree();
    for (int i = 0; i < 600; ++i) search.expand();
    for (const ClRrtSearch::Branch& b : search.branches())
      longest = std::max(longest, b.guide.length());
  }
  EXPECT_LE(longest, 1000.0);
  EXPECT_GT(longest, ClRrtParams{}.max_branch_length);  // arcs longer than a branch do occur
}

}  // namespace
}  // namespace dockpilot
