#include "dockpilot/planning/CascadePlanner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dockpilot/collision/TwoLevelCollisionChecker.hpp"
#include "dockpilot/planning/IamPlanner.hpp"

namespace dockpilot {
namespace {

Scenario dock(TrailerAxleState start) {
  Scenario sc;
  sc.workspace = {0.0, 0.0, 100.0, 60.0};
  ParkingSlot s;
  s.id = "S";
  s.width = 4.0;
  s.pose = {51.75, 56.4, -M_PI / 2};
  sc.slots.push_back(s);
  sc.target_slot = "S";
  sc.initial = start;
  return sc;
}
const TrailerAxleState kStart{0.0073694960711589985, 0.15420739032300546, 39.434135899552516,
                              22.51701057174465};

SelectorModel model_around(const Scenario& sc) {
  SelectorModel m;
  m.start_mean = AlgorithmSelector::relative_start(sc.initial, sc.slots[0]);
  m.start_cov = Eigen::Vector4d(25.0, 25.0, 0.1, 0.1).asDiagonal();
  m.box_mean = Eigen::Vector4d(0.0, -20.0, 40.0, 20.0);
  m.box_cov = Eigen::Vector4d(0.01, 0.01, 0.01, 0.01).asDiagonal();
  m.mu_threshold = 0.5;
  m.rho_threshold = 0.2;
  return m;
}

TEST(AlgorithmSelector, RelativeStartAndLikelihood) {
  const Scenario sc = dock(kStart);
  const Eigen::Vector4d p = AlgorithmSelector::relative_start(sc.initial, sc.slots[0]);
  // Slot yaw -pi/2: x along -y (out of the slot), y along +x.
  EXPECT_NEAR(p[0], 56.4 - kStart.y, 1e-12);
  EXPECT_NEAR(p[1], kStart.x - 51.75, 1e-12);
  EXPECT_NEAR(p[2], wrap_angle(kStart.beta + M_PI / 2), 1e-12);
  AlgorithmSelector sel(model_around(sc));
  const SelectorDecision d = sel.decide(sc, sc.initial, sc.slots[0]);
  EXPECT_NEAR(d.likelihood, 1.0, 1e-12);  // at the mean
  EXPECT_NEAR(d.p_f, 1.0, 1e-12);         // the box fits the 100 x 60 yard
  EXPECT_NEAR(d.rho_obs, 0.0, 1e-12);     // empty yard
  EXPECT_TRUE(d.choose_iam);
  // 3 sigma away in x: likelihood exp(-4.5).
  TrailerAxleState far = kStart;
  far.y -= 15.0;
  EXPECT_NEAR(sel.decide(sc, far, sc.slots[0]).likelihood, std::exp(-4.5), 1e-9);
}

TEST(AlgorithmSelector, FitIsTheMaximumLikelihoodEstimate) {
  std::vector<Eigen::Vector4d> s = {
      {1, 2, 0, 0}, {3, 2, 0.2, 0}, {1, 4, 0, 0.2}, {3, 4, 0.2, 0.2}, {2, 3, 0.1, 0.1}};
  Eigen::Vector4d mean;
  Eigen::Matrix4d cov;
  AlgorithmSelector::fit(s, mean, cov);
  EXPECT_NEAR(mean[0], 2.0, 1e-12);
  EXPECT_NEAR(mean[3], 0.1, 1e-12);
  EXPECT_NEAR(cov(0, 0), 0.8 + 1e-6, 1e-12);  // 1/n sum (x - mean)^2 = 4/5
  EXPECT_THROW(AlgorithmSelector::fit({{0, 0, 0, 0}}, mean, cov), std::invalid_argument);
}

TEST(CascadePlanner, RunsIamWhenChosenAndSaysNotSelectedWithoutFallback) {
  const Scenario sc = dock(kStart);
  TwoLevelCollisionChecker chk(sc);
  {
    CascadePlanner cas(AlgorithmSelector(model_around(sc)),
                       std::make_unique<IamPlanner>(sc.vehicle), nullptr);
    PlanningRequest req(sc, chk);
    const Plan p = cas.plan(req);
    EXPECT_TRUE(p.stats.iam_chosen);
    EXPECT_EQ(p.status, PlanStatus::Solved);
    EXPECT_EQ(p.planner, "iam");
  }
  {
    SelectorModel m = model_around(sc);
    m.mu_threshold = 2.0;  // never IAM
    CascadePlanner cas(AlgorithmSelector(m), std::make_unique<IamPlanner>(sc.vehicle), nullptr);
    PlanningRequest req(sc, chk);
    const Plan p = cas.plan(req);
    EXPECT_FALSE(p.stats.iam_chosen);
    EXPECT_EQ(p.status, PlanStatus::NotSelected);
  }
  {
    // Not chosen, with a fallback: the fallback's plan (here another IAM instance) is returned.
    SelectorModel m = model_around(sc);
    m.mu_threshold = 2.0;
    CascadePlanner cas(AlgorithmSelector(m), std::make_unique<IamPlanner>(sc.vehicle),
                       std::make_unique<IamPlanner>(sc.vehicle));
    PlanningRequest req(sc, chk);
    EXPECT_TRUE(cas.plan(req).solved());
  }
}

}  // namespace
}  // namespace dockpilot
