#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dockpilot/planning/PlanPostProcessor.hpp"
#include "dockpilot/planning/Planner.hpp"

namespace dockpilot {

/// One try of the search: a planner and how it is seeded. Not owned.
struct DrivableAttempt {
  Planner* planner = nullptr;
  /// The planner samples (CL-RRT, the cascade's fallback): later rounds run it with other seeds.
  /// A deterministic planner (IAM) runs in the first round only.
  bool seeded = true;
  /// Index of an earlier attempt that is strictly less constrained (e.g. the same tree with a
  /// looser hitch bound): once that one ended without a solution, this one is skipped. -1: none.
  int pointless_after = -1;
};

struct DrivablePlanResult {
  /// The planner's plan of the accepted attempt (or of the last attempt when none was).
  Plan raw;
  /// What the planner call that made `raw` found besides it (Planner::plan's PlannerData).
  PlannerData data;
  /// The post-processed plan (PlanPostProcessor). processed.drivable says whether a drivable
  /// plan was found; when not, processed.plan is an unsolved plan (NoSolution, or the planner's
  /// own status when the request itself cannot be planned) and processed.why says why.
  PostProcessed processed;
  int attempts = 0;           ///< planner calls made
  int solved_attempts = 0;    ///< of them, those whose planner returned a solved plan
  int accepted_attempt = -1;  ///< index into the attempts of the accepted one, -1 when none
  std::uint64_t accepted_seed = 0;
  /// The accepted plan keeps the tracking margin (search's `with_margin`; true without one).
  bool keeps_margin = true;
  /// One line per failed attempt: "<planner> seed <n>: <why>".
  std::vector<std::string> failures;
  bool found() const { return processed.drivable; }
};

/// A plan is a result only when it is drivable: runs the attempts in order, round after round
/// with new seeds, until one planner's plan survives the post-processing (PlanPostProcessor:
/// the closed-loop rollout from the vehicle's pose, collision-checked, ending at the planned
/// end), the request's stop condition fires, or max_rounds rounds are spent. Planners that
/// sample often find a drivable plan with another seed or another tree configuration when the
/// first one's rollout collides or ends off the slot; before that, a planner with several
/// solutions offers the others (PlanningRequest::accept). An attempt whose search ended
/// without a solution is not repeated with other seeds unless it is the last one, and an attempt
/// marked pointless_after a looser one that found nothing is skipped. A request that no attempt could plan for
/// a reason of the request itself (start or goal in collision, invalid input) is not retried.
/// Deterministic for a given request seed.
class DrivablePlanSearch {
 public:
  /// `threads` 2: while an attempt runs, the one that follows it when it fails runs beside it
  /// on a second thread (cancelled when not needed): on an idle core a search of several
  /// attempts takes less wall time. The result is the same as with 1 (attempts are concluded in
  /// the same order; only the budget's clock can differ), at the cost of the CPU time of the
  /// attempts started in vain - on a loaded machine that CPU is taken from the search itself.
  explicit DrivablePlanSearch(std::vector<DrivableAttempt> attempts,
                              PlanPostProcessor post_processor = PlanPostProcessor(),
                              int max_rounds = 8, int threads = 1);

  /// Plans `request` and post-processes from `vehicle_pose` (trailer-axle form; usually
  /// request.start). With `with_margin` (a checker of the same scene whose vehicle footprint is
  /// grown by a tracking margin), a plan whose rollout keeps that margin is preferred: one that
  /// keeps only the request's checker is kept as a fallback, returned when no attempt (at most
  /// kFallbackAttempts more) keeps the margin - a driven truck is some centimetres off its plan,
  /// and plans grazing the workspace edge or a safety zone were driven into them.
  DrivablePlanResult search(const PlanningRequest& request, const TrailerAxleState& vehicle_pose,
                            const StateValidityChecker* with_margin = nullptr) const;
  static constexpr int kFallbackAttempts = 3;

  const PlanPostProcessor& post_processor() const { return post_processor_; }
  int threads() const { return threads_; }

 private:
  /// What one planner call gave, before the search draws conclusions from it.
  struct Candidate {
    PostProcessed pp;                   ///< against with_margin (or the request's checker)
    std::optional<PostProcessed> plain; ///< against the request's checker, when pp collided
    Plan plan;                          ///< the candidate, kept when plain is drivable
  };
  struct Outcome {
    Plan raw;
    PlannerData data;
    std::vector<Candidate> candidates;  ///< in the order the planner offered them
  };
  struct Step {
    std::size_t attempt = 0;
    int round = 0;
  };
  Outcome run_attempt(std::size_t i, const PlanningRequest& request, std::uint64_t seed,
                      const TrailerAxleState& vehicle_pose,
                      const StateValidityChecker* with_margin, bool need_plain,
                      const std::function<bool()>& cancelled) const;
  /// The attempt run after `from` given `exhausted`; nullopt when the rounds are spent.
  std::optional<Step> next_step(Step from, const std::vector<bool>& exhausted) const;
  std::optional<Step> scan(std::size_t i, int round, const std::vector<bool>& exhausted) const;
  bool skipped(std::size_t i, int round, const std::vector<bool>& exhausted) const;

  std::vector<DrivableAttempt> attempts_;
  PlanPostProcessor post_processor_;
  int max_rounds_;
  int threads_;
};

}  // namespace dockpilot
