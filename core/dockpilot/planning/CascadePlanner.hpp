#pragma once

#include <memory>

#include "dockpilot/planning/AlgorithmSelector.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace dockpilot {

/// The cascade of 4.1 (Figure 4.1): the selector decides whether IAM fits the case; IAM runs if
/// chosen, and the sampling planner runs when IAM is not chosen or fails. Both planners are
/// behind the Planner interface; `fallback` may be null (then a case IAM does not take ends with
/// PlanStatus::NotSelected, or IAM's own status when it was chosen and failed). The plan's
/// `planner` names the planner that produced it; stats carry mu_L, rho_obs and the choice, and so
/// does PlannerData::selector (with the figures of the planner that ran).
class CascadePlanner : public Planner {
 public:
  CascadePlanner(AlgorithmSelector selector, std::unique_ptr<Planner> iam,
                 std::unique_ptr<Planner> fallback);

  std::string name() const override { return "cascade"; }
  Plan plan(const PlanningRequest& request, PlannerData* data = nullptr) const override;

  const AlgorithmSelector& selector() const { return selector_; }

 private:
  AlgorithmSelector selector_;
  std::unique_ptr<Planner> iam_;
  std::unique_ptr<Planner> fallback_;
};

}  // namespace dockpilot
