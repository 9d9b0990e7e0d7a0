#include "planning/DrivablePlanSearch.hpp"

#include <optional>
#include <stdexcept>
#include <utility>

namespace dockpilot {

DrivablePlanSearch::DrivablePlanSearch(std::vector<DrivableAttempt> attempts,
                                       PlanPostProcessor post_processor, int max_rounds)
    : attempts_(std::move(attempts)),
      post_processor_(std::move(post_processor)),
      max_rounds_(max_rounds) {
  if (attempts_.empty()) throw std::invalid_argument("DrivablePlanSearch: no attempts");
  for (std::size_t i = 0; i < attempts_.size(); ++i) {
    if (attempts_[i].planner == nullptr)
      throw std::invalid_argument("DrivablePlanSearch: null planner");
    if (attempts_[i].pointless_after >= static_cast<int>(i))
      throw std::invalid_argument("DrivablePlanSearch: pointless_after must name an earlier attempt");
  }
  if (max_rounds_ < 1) throw std::invalid_argument("DrivablePlanSearch: max_rounds must be >= 1");
}

namespace {
// Statuses that say the request itself cannot be planned: another seed changes nothing.
bool request_failure(PlanStatus s) {
  return s == PlanStatus::StartInCollision || s == PlanStatus::GoalInCollision ||
         s == PlanStatus::InvalidInput || s == PlanStatus::NoEscape;
}
}  // namespace

bool DrivablePlanSearch::skipped(std::size_t i, int round, const std::vector<bool>& exhausted) const {
  const DrivableAttempt& a = attempts_[i];
  // A tree more constrained than one that found no path finds none either.
  if (a.pointless_after >= 0 && exhausted[static_cast<std::size_t>(a.pointless_after)]) return true;
  // A search that spent its whole iteration budget without a solution rarely finds one with
  // another seed; the last (least constrained) attempt keeps trying while rounds remain.
  return round > 0 && exhausted[i] && i + 1 < attempts_.size();
}

DrivablePlanResult DrivablePlanSearch::search(const PlanningRequest& request,
                                              const TrailerAxleState& vehicle_pose,
                                              const StateValidityChecker* with_margin) const {
  DrivablePlanResult out;
  std::optional<DrivablePlanResult> fallback;
  int since_fallback = 0;
  PlanningRequest req = request;
  bool any_solved = false, any_no_solution = false, spent = false;
  // Attempts whose search ended without a solution (not cut by the budget).
  std::vector<bool> exhausted(attempts_.size(), false);
  for (int round = 0; round < max_rounds_ && !spent; ++round) {
    for (std::size_t i = 0; i < attempts_.size(); ++i) {
      const DrivableAttempt& a = attempts_[i];
      if (round > 0 && !a.seeded) continue;
      if (skipped(i, round, exhausted)) continue;
      if ((out.attempts > 0 && request.stop_requested()) ||
          (fallback && since_fallback >= kFallbackAttempts)) {
        spent = true;
        break;
      }
      if (fallback) ++since_fallback;
      // Rounds step the seed by a large odd number so that the seeds of round r never meet
      // those a caller would pass for its next request (seed + 1).
      req.seed = request.seed + static_cast<std::uint64_t>(round) * 7919u;
      const std::string who = a.planner->name() + " seed " + std::to_string(req.seed);
      // Every solved plan the planner offers is post-processed here; a planner with several
      // solutions (the CL-RRT's tree) offers the next one when this says no, which costs one
      // post-processing instead of another search.
      std::optional<PostProcessed> taken;
      int offered = 0;
      bool fallback_here = false;
      req.accept = [&](const Plan& candidate) {
        const std::string which =
            offered == 0 ? who : who + " solution " + std::to_string(offered + 1);
        ++offered;
        PostProcessed pp = post_processor_.process(
            candidate, with_margin ? *with_margin : req.checker, vehicle_pose);
        if (pp.drivable) {
          taken = std::move(pp);
          return true;
        }
        if (with_margin && !fallback && pp.rollout.status == RolloutStatus::Collision) {
          PostProcessed plain = post_processor_.process(candidate, req.checker, vehicle_pose);
          if (plain.drivable) {
            fallback = out;
            fallback->raw = candidate;
            fallback->processed = std::move(plain);
            fallback->accepted_attempt = static_cast<int>(i);
            fallback->accepted_seed = req.seed;
            fallback->keeps_margin = false;
            fallback_here = true;
          }
        }
        out.failures.push_back(which + ": solved, not drivable: " + pp.why);
        return false;
      };
      Plan raw = a.planner->plan(req);
      ++out.attempts;
      if (!raw.solved()) {
        out.failures.push_back(who + ": " + to_string(raw.status));
        if (request_failure(raw.status) && !any_solved) {
          out.raw = std::move(raw);
          out.processed.plan = out.raw;
          out.processed.why =
              std::string("the request cannot be planned: ") + to_string(out.raw.status);
          return out;
        }
        any_no_solution = any_no_solution || raw.status == PlanStatus::NoSolution;
        if (raw.status == PlanStatus::NoSolution) exhausted[i] = true;
        out.raw = std::move(raw);
        continue;
      }
      any_solved = true;
      ++out.solved_attempts;
      // A planner that ignores `accept` returns its plan unchecked.
      if (offered == 0) (void)req.accept(raw);
      // The returned plan's statistics (a cascade adds its own) over the offered candidate's.
      if (fallback_here) fallback->raw.stats = fallback->processed.plan.stats = raw.stats;
      if (taken) {
        taken->plan.stats = raw.stats;
        out.raw = std::move(raw);
        out.processed = std::move(*taken);
        out.accepted_attempt = static_cast<int>(i);
        out.accepted_seed = req.seed;
        return out;
      }
      out.raw = std::move(raw);
    }
  }
  if (fallback) {
    fallback->attempts = out.attempts;
    fallback->solved_attempts = out.solved_attempts;
    fallback->failures = std::move(out.failures);
    return std::move(*fallback);
  }
  out.processed = PostProcessed{};
  out.processed.plan = out.raw;
  out.processed.plan.maneuvers.clear();
  // Never `solved` without a drivable plan; the budget's own status only when no attempt
  // finished before it fired.
  out.processed.plan.status =
      any_solved || any_no_solution ? PlanStatus::NoSolution : out.raw.status;
  if (out.processed.plan.status == PlanStatus::Solved)
    out.processed.plan.status = PlanStatus::NoSolution;
  std::string why = "no drivable plan after " + std::to_string(out.attempts) + " attempt" +
                    (out.attempts == 1 ? "" : "s");
  if (!out.failures.empty()) why += " (last: " + out.failures.back() + ")";
  out.processed.why = why;
  return out;
}

}  // namespace dockpilot
