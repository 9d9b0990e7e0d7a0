#include "dockpilot/planning/CascadePlanner.hpp"

#include <stdexcept>

namespace dockpilot {

CascadePlanner::CascadePlanner(AlgorithmSelector selector, std::unique_ptr<Planner> iam,
                               std::unique_ptr<Planner> fallback)
    : selector_(std::move(selector)), iam_(std::move(iam)), fallback_(std::move(fallback)) {
  if (!iam_) throw std::invalid_argument("CascadePlanner: the IAM planner is required");
}

Plan CascadePlanner::plan(const PlanningRequest& req, PlannerData* data) const {
  const ParkingSlot* slot = find_slot(req.scenario, req.target_slot);
  if (!slot) {
    Plan p;
    p.planner = name();
    p.status = PlanStatus::InvalidInput;
    return p;
  }
  const SelectorDecision d = selector_.decide(req.scenario, req.start, *slot);
  if (data) data->selector = d;
  auto tag = [&](Plan p) {
    p.stats.mu_l = d.mu_l;
    p.stats.rho_obs = d.rho_obs;
    p.stats.iam_chosen = d.choose_iam;
    return p;
  };
  Plan first;
  if (d.choose_iam) {
    first = iam_->plan(req, data);
    if (first.solved() || !fallback_ || first.status == PlanStatus::StartInCollision ||
        first.status == PlanStatus::GoalInCollision || first.status == PlanStatus::InvalidInput)
      return tag(std::move(first));
  }
  if (!fallback_) {
    Plan p;
    p.planner = name();
    p.status = PlanStatus::NotSelected;
    return tag(std::move(p));
  }
  Plan second = fallback_->plan(req, data);
  if (d.choose_iam) {
    // Effort of the failed IAM attempt is part of the cascade's effort.
    second.stats.evaluations += first.stats.evaluations;
    second.stats.collision_checks += first.stats.collision_checks;
  }
  return tag(std::move(second));
}

}  // namespace dockpilot
