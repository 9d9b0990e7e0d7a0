#include "dockpilot/planning/DrivablePlanSearch.hpp"

#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

namespace dockpilot {

DrivablePlanSearch::DrivablePlanSearch(std::vector<DrivableAttempt> attempts,
                                       PlanPostProcessor post_processor, int max_rounds,
                                       int threads)
    : attempts_(std::move(attempts)),
      post_processor_(std::move(post_processor)),
      max_rounds_(max_rounds),
      threads_(threads) {
  if (threads_ < 1 || threads_ > 2)
    throw std::invalid_argument("DrivablePlanSearch: threads must be 1 or 2");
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

DrivablePlanSearch::Outcome DrivablePlanSearch::run_attempt(
    std::size_t i, const PlanningRequest& request, std::uint64_t seed,
    const TrailerAxleState& vehicle_pose, const StateValidityChecker* with_margin, bool need_plain,
    const std::function<bool()>& cancelled) const {
  Outcome o;
  PlanningRequest req = request;
  req.seed = seed;
  if (cancelled) req.stop = request.stop || StopCondition::cancelled_when(cancelled);
  // Every solved plan the planner offers is post-processed here; a planner with several
  // solutions (the CL-RRT's tree) offers the next one when this says no, which costs one
  // post-processing instead of another search. Only what the candidate itself decides is
  // computed; search() draws the conclusions in attempt order.
  req.accept = [&](const Plan& candidate) {
    Candidate c;
    c.pp = post_processor_.process(candidate, with_margin ? *with_margin : request.checker,
                                   vehicle_pose);
    const bool drivable = c.pp.drivable;
    if (!drivable && with_margin && need_plain && c.pp.rollout.status == RolloutStatus::Collision)
      c.plain = post_processor_.process(candidate, request.checker, vehicle_pose);
    if (c.plain && c.plain->drivable) c.plan = candidate;
    o.candidates.push_back(std::move(c));
    return drivable;
  };
  o.raw = attempts_[i].planner->plan(req, &o.data);
  // A planner that ignores `accept` returns its plan unchecked.
  if (o.raw.solved() && o.candidates.empty()) (void)req.accept(o.raw);
  return o;
}

std::optional<DrivablePlanSearch::Step> DrivablePlanSearch::next_step(
    Step from, const std::vector<bool>& exhausted) const {
  return scan(from.attempt + 1, from.round, exhausted);
}

std::optional<DrivablePlanSearch::Step> DrivablePlanSearch::scan(
    std::size_t i, int round, const std::vector<bool>& exhausted) const {
  for (; round < max_rounds_; ++round, i = 0) {
    for (; i < attempts_.size(); ++i) {
      if (round > 0 && !attempts_[i].seeded) continue;
      if (skipped(i, round, exhausted)) continue;
      return Step{i, round};
    }
  }
  return std::nullopt;
}

namespace {
// A planner call running beside the search's own (DrivablePlanSearch::threads 2): cancelled and
// joined when the search goes another way or returns.
template <class Outcome>
struct Speculation {
  std::size_t attempt = 0;
  int round = 0;
  std::shared_ptr<std::atomic<bool>> cancel;
  std::future<Outcome> result;
  ~Speculation() {
    if (cancel) cancel->store(true);
    if (result.valid()) result.wait();
  }
};
}  // namespace

DrivablePlanResult DrivablePlanSearch::search(const PlanningRequest& request,
                                              const TrailerAxleState& vehicle_pose,
                                              const StateValidityChecker* with_margin) const {
  DrivablePlanResult out;
  std::optional<DrivablePlanResult> fallback;
  int since_fallback = 0;
  bool any_solved = false, any_no_solution = false;
  // Attempts whose search ended without a solution (not cut by the budget).
  std::vector<bool> exhausted(attempts_.size(), false);
  // Rounds step the seed by a large odd number so that the seeds of round r never meet those
  // a caller would pass for its next request (seed + 1).
  auto seed_of = [&](int round) {
    return request.seed + static_cast<std::uint64_t>(round) * 7919u;
  };
  std::unique_ptr<Speculation<Outcome>> spec;
  std::optional<Step> step = scan(0, 0, exhausted);
  while (step) {
    const auto [i, round] = *step;
    if ((out.attempts > 0 && request.stop.stop_requested()) ||
        (fallback && since_fallback >= kFallbackAttempts))
      break;
    if (fallback) ++since_fallback;
    // The attempt that follows when this one fails, started beside it on a second thread.
    // Its planner must be another instance (a planner is not re-entrant), and none is started
    // once a fallback exists: the search ends within kFallbackAttempts then.
    Outcome o;
    const bool have_spec = spec && spec->attempt == i && spec->round == round;
    if (!have_spec) spec.reset();
    std::unique_ptr<Speculation<Outcome>> running = std::move(spec);
    if (threads_ > 1 && !fallback) {
      const std::optional<Step> guess = next_step(*step, exhausted);
      if (guess && attempts_[guess->attempt].planner != attempts_[i].planner) {
        spec = std::make_unique<Speculation<Outcome>>();
        spec->attempt = guess->attempt;
        spec->round = guess->round;
        spec->cancel = std::make_shared<std::atomic<bool>>(false);
        auto cancel = spec->cancel;
        const std::size_t gi = guess->attempt;
        const std::uint64_t gseed = seed_of(guess->round);
        spec->result = std::async(std::launch::async, [this, gi, gseed, cancel, &request,
                                                       &vehicle_pose, with_margin] {
          return run_attempt(gi, request, gseed, vehicle_pose, with_margin, true,
                             [cancel] { return cancel->load(); });
        });
      }
    }
    if (running) {
      o = running->result.get();
      running->cancel.reset();
    } else {
      o = run_attempt(i, request, seed_of(round), vehicle_pose, with_margin, !fallback, {});
    }

    const std::uint64_t seed = seed_of(round);
    const std::string who = attempts_[i].planner->name() + " seed " + std::to_string(seed);
    bool fallback_here = false;
    std::optional<PostProcessed> taken;
    for (std::size_t k = 0; k < o.candidates.size(); ++k) {
      Candidate& c = o.candidates[k];
      if (c.pp.drivable) {
        taken = std::move(c.pp);
        break;
      }
      if (with_margin && !fallback && c.plain && c.plain->drivable) {
        fallback = out;
        fallback->raw = std::move(c.plan);
        fallback->data = o.data;
        fallback->processed = std::move(*c.plain);
        fallback->accepted_attempt = static_cast<int>(i);
        fallback->accepted_seed = seed;
        fallback->keeps_margin = false;
        fallback_here = true;
      }
      const std::string which = k == 0 ? who : who + " solution " + std::to_string(k + 1);
      out.failures.push_back(which + ": solved, not drivable: " + c.pp.why);
    }
    Plan raw = std::move(o.raw);
    ++out.attempts;
    if (!raw.solved()) {
      out.failures.push_back(who + ": " + to_string(raw.status));
      if (request_failure(raw.status) && !any_solved) {
        out.raw = std::move(raw);
        out.data = std::move(o.data);
        out.processed.plan = out.raw;
        out.processed.why =
            std::string("the request cannot be planned: ") + to_string(out.raw.status);
        return out;
      }
      any_no_solution = any_no_solution || raw.status == PlanStatus::NoSolution;
      if (raw.status == PlanStatus::NoSolution) exhausted[i] = true;
      out.raw = std::move(raw);
      out.data = std::move(o.data);
      step = next_step(*step, exhausted);
      continue;
    }
    any_solved = true;
    ++out.solved_attempts;
    // The returned plan's statistics (a cascade adds its own) over the offered candidate's.
    if (fallback_here) fallback->raw.stats = fallback->processed.plan.stats = raw.stats;
    if (taken) {
      taken->plan.stats = raw.stats;
      out.raw = std::move(raw);
      out.data = std::move(o.data);
      out.processed = std::move(*taken);
      out.accepted_attempt = static_cast<int>(i);
      out.accepted_seed = seed;
      return out;
    }
    out.raw = std::move(raw);
    out.data = std::move(o.data);
    step = next_step(*step, exhausted);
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
