#include "dockpilot/planning/NodeGridIndex.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dockpilot/planning/PortableRandom.hpp"

namespace dockpilot {
namespace {

TEST(NodeGridIndex, BestMatchesBruteForce) {
  PortableRandom rng(5);
  std::vector<double> xs, ys, extra;
  NodeGridIndex idx(3.0);
  for (int i = 0; i < 2000; ++i) {
    xs.push_back(rng.uniform(-50.0, 80.0));
    ys.push_back(rng.uniform(-20.0, 40.0));
    extra.push_back(rng.uniform() < 0.1 ? INFINITY : rng.uniform(0.0, 20.0));
    idx.insert(i, xs.back(), ys.back());
  }
  std::vector<std::pair<double, int>> got;
  for (int q = 0; q < 200; ++q) {
    const double qx = rng.uniform(-70.0, 100.0), qy = rng.uniform(-40.0, 60.0);
    auto score = [&](int id) { return std::hypot(xs[id] - qx, ys[id] - qy) + extra[id]; };
    const int scored = idx.best(qx, qy, 5, score, got);
    std::vector<std::pair<double, int>> all;
    for (int i = 0; i < 2000; ++i)
      if (std::isfinite(score(i))) all.push_back({score(i), i});
    std::sort(all.begin(), all.end());
    all.resize(5);
    EXPECT_EQ(got, all);
    EXPECT_LE(scored, 2000);
  }
  // A query amid dense nodes scores only a small part of the tree.
  auto near = [&](int id) { return std::hypot(xs[id] - 10.0, ys[id] - 10.0); };
  EXPECT_LT(idx.best(10.0, 10.0, 3, near, got), 200);
}

TEST(NodeGridIndex, EraseRemoves) {
  NodeGridIndex idx(2.0);
  idx.insert(0, 1.0, 1.0);
  idx.insert(1, 1.5, 1.0);
  idx.erase(0, 1.0, 1.0);
  EXPECT_EQ(idx.size(), 1u);
  std::vector<std::pair<double, int>> got;
  idx.best(
      1.0, 1.0, 3, [](int) { return 0.5; }, got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].second, 1);
}

}  // namespace
}  // namespace dockpilot
