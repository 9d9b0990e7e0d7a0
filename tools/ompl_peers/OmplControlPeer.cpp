#include "OmplControlPeer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SimpleDirectedControlSampler.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/planning/EndpointCheck.hpp"

namespace dockpilot {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;

// State layout: 0 = SE2 (truck rear axle x, y, beta), 1 = SO2 (delta), 2 = R^1 (alpha).
struct Vehicle5 {
  TruckAxleState s;
  double alpha = 0.0;
};

Vehicle5 read(const ob::State* st) {
  const auto* cs = st->as<ob::CompoundState>();
  const auto* se = cs->as<ob::SE2StateSpace::StateType>(0);
  Vehicle5 v;
  v.s.x = se->getX();
  v.s.y = se->getY();
  v.s.beta = se->getYaw();
  v.s.delta = cs->as<ob::SO2StateSpace::StateType>(1)->value;
  v.alpha = cs->as<ob::RealVectorStateSpace::StateType>(2)->values[0];
  return v;
}

// OMPL's SO2 range is [-pi, pi) (SO2StateSpace::satisfiesBounds rejects +pi), ours (-pi, pi]:
// a slot facing -x (yaw pi, every construction-site slot) was an out-of-bounds start state and
// the planners gave up before growing a single node.
double so2_angle(double a) {
  const double w = wrap_angle(a);
  return w >= std::numbers::pi ? -std::numbers::pi : w;
}

void write(ob::State* st, const Vehicle5& v) {
  auto* cs = st->as<ob::CompoundState>();
  auto* se = cs->as<ob::SE2StateSpace::StateType>(0);
  se->setX(v.s.x);
  se->setY(v.s.y);
  se->setYaw(so2_angle(v.s.beta));
  cs->as<ob::SO2StateSpace::StateType>(1)->value = so2_angle(v.s.delta);
  cs->as<ob::RealVectorStateSpace::StateType>(2)->values[0] = v.alpha;
}

double gear_speed(double gear) {
  return gear >= 0.0 ? 2.78 : -1.39;
}

class Propagator : public oc::StatePropagator {
 public:
  Propagator(const oc::SpaceInformationPtr& si, const VehicleParams& vp, double step)
      : oc::StatePropagator(si), model_(vp), step_(step) {}
  void propagate(const ob::State* state, const oc::Control* control, double duration,
                 ob::State* result) const override {
    const double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    Vehicle5 v = read(state);
    const VehicleParams& vp = model_.params();
    const double speed = gear_speed(u[1]);
    const int n = std::max(1, static_cast<int>(std::ceil(duration / step_ - 1e-9)));
    const double dt = duration / n;
    for (int i = 0; i < n; ++i) {
      // The control is the steering rate, so the steering angle and its rate stay in bounds.
      v.alpha = std::clamp(v.alpha + u[0] * dt, -vp.alpha_max, vp.alpha_max);
      v.s = model_.step(v.s, speed, v.alpha, dt, 2);
    }
    write(result, v);
  }

 private:
  KinematicModel model_;
  double step_;
};

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const dockpilot::StateValidityChecker& checker,
           const VehicleParams& vp)
      : ob::StateValidityChecker(si), checker_(checker), vp_(vp) {}
  bool isValid(const ob::State* st) const override {
    const Vehicle5 v = read(st);
    if (std::abs(hitch_angle(v.s.beta, v.s.delta)) > vp_.gamma_max) return false;
    if (std::abs(v.alpha) > vp_.alpha_max + 1e-12) return false;
    return checker_.is_valid(v.s);
  }

 private:
  const dockpilot::StateValidityChecker& checker_;
  VehicleParams vp_;
};

// KPIECE1's projection: truck rear axle (x, y) and the trailer yaw, because reaching the goal
// needs the trailer's heading as much as the position (a plane-only grid lets the planner
// cover the yard without ever turning the trailer round).
class PoseProjection : public ob::ProjectionEvaluator {
 public:
  PoseProjection(const ob::StateSpace* space, double cx, double cy, double cyaw)
      : ob::ProjectionEvaluator(space), cx_(cx), cy_(cy), cyaw_(cyaw) {}
  unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override { cellSizes_ = {cx_, cy_, cyaw_}; }
  void project(const ob::State* st, Eigen::Ref<Eigen::VectorXd> proj) const override {
    const auto* cs = st->as<ob::CompoundState>();
    const auto* se = cs->as<ob::SE2StateSpace::StateType>(0);
    proj(0) = se->getX();
    proj(1) = se->getY();
    proj(2) = cs->as<ob::SO2StateSpace::StateType>(1)->value;
  }

 private:
  double cx_, cy_, cyaw_;
};

// The truck's configuration within the Table 6.3 tolerances; distance normalised so that the
// region is distanceGoal <= 1. Sampleable over the whole region (any steering angle, trailer-axle
// position in the disc, both yaws in their bands, hitch bound and collision respected), so goal
// biasing steers towards many goal states, not only the one exact pose.
class PoseGoal : public ob::GoalSampleableRegion {
 public:
  PoseGoal(const ob::SpaceInformationPtr& si, const TruckAxleState& goal, const VehicleParams& vp,
           const ClRrtGoalTolerance& tol)
      : ob::GoalSampleableRegion(si), goal_(goal), vp_(vp), tol_(tol) {
    threshold_ = 1.0;
    const TrailerAxleState t = to_trailer_axle(goal, vp);
    goal_trailer_ = t;
  }
  double distanceGoal(const ob::State* st) const override {
    const Vehicle5 v = read(st);
    const TrailerAxleState t = to_trailer_axle(v.s, vp_);
    return std::max({std::hypot(t.x - goal_trailer_.x, t.y - goal_trailer_.y) / tol_.distance,
                     std::abs(wrap_angle(v.s.beta - goal_.beta)) / tol_.beta,
                     std::abs(wrap_angle(v.s.delta - goal_.delta)) / tol_.delta});
  }
  void sampleGoal(ob::State* st) const override {
    // Rejection sampling inside the region; the exact pose (always valid: it was checked) after
    // a few failed draws.
    for (int k = 0; k < 20; ++k) {
      const double r = tol_.distance * std::sqrt(rng_.uniform01());
      const double a = rng_.uniformReal(-std::numbers::pi, std::numbers::pi);
      TrailerAxleState t = goal_trailer_;
      t.x += r * std::cos(a);
      t.y += r * std::sin(a);
      t.beta = goal_.beta + rng_.uniformReal(-tol_.beta, tol_.beta);
      t.delta = goal_.delta + rng_.uniformReal(-tol_.delta, tol_.delta);
      const Vehicle5 v{to_truck_axle(t, vp_), rng_.uniformReal(-vp_.alpha_max, vp_.alpha_max)};
      write(st, v);
      if (si_->satisfiesBounds(st) && si_->isValid(st)) return;
    }
    write(st, {goal_, 0.0});
  }
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned>::max(); }

 private:
  TruckAxleState goal_;
  VehicleParams vp_;
  ClRrtGoalTolerance tol_;
  TrailerAxleState goal_trailer_;
  mutable ompl::RNG rng_;
};

}  // namespace

const char* to_string(OmplPeerKind k) {
  switch (k) {
    case OmplPeerKind::Rrt:
      return "ompl_rrt";
    case OmplPeerKind::Kpiece1:
      return "ompl_kpiece1";
    case OmplPeerKind::Sst:
      return "ompl_sst";
  }
  return "ompl";
}

bool ompl_peers_available() { return true; }

void seed_ompl(std::uint64_t seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967295u + 1u));
}

ClRrtResult solve_with_ompl(OmplPeerKind kind, const VehicleParams& vp, const ClRrtProblem& pb,
                            const StateValidityChecker& checker,
                            const StopCondition& stop, const OmplPeerParams& op) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ClRrtResult res;
  const TruckAxleState truck_target = to_truck_axle(pb.truck_target, vp);
  const TruckAxleState slot_root = to_truck_axle(pb.slot_root, vp);
  const PlanStatus ends = check_endpoints(checker, vp, truck_target, slot_root);
  if (ends != PlanStatus::Solved) {
    res.status = ends;
    return res;
  }

  // The truck rear axle may stand up to the trailer's length outside the trailer-axle workspace
  // only if the checker allows it; bounds of the workspace grown by the vehicle length.
  const Workspace& w = pb.workspace;
  auto se2 = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b2(2);
  b2.setLow(0, w.x_min);
  b2.setHigh(0, w.x_max);
  b2.setLow(1, w.y_min);
  b2.setHigh(1, w.y_max);
  se2->setBounds(b2);
  auto so2 = std::make_shared<ob::SO2StateSpace>();
  auto steer = std::make_shared<ob::RealVectorStateSpace>(1);
  steer->setBounds(-vp.alpha_max, vp.alpha_max);
  auto space = std::make_shared<ob::CompoundStateSpace>();
  space->addSubspace(se2, 1.0);
  space->addSubspace(so2, 2.0);  // [m/rad]: trailer yaw matters about as much as truck yaw
  space->addSubspace(steer, 0.5);
  space->registerDefaultProjection(std::make_shared<PoseProjection>(
      space.get(), (w.x_max - w.x_min) / op.projection_cells,
      (w.y_max - w.y_min) / op.projection_cells, 2.0 * std::numbers::pi / op.projection_yaw_cells));

  auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds cb(2);
  cb.setLow(0, -vp.alpha_rate_max);
  cb.setHigh(0, vp.alpha_rate_max);
  cb.setLow(1, -1.0);
  cb.setHigh(1, 1.0);
  cspace->setBounds(cb);

  auto si = std::make_shared<oc::SpaceInformation>(space, cspace);
  si->setStatePropagator(std::make_shared<Propagator>(si, vp, op.propagation_step));
  si->setStateValidityChecker(std::make_shared<Validity>(si, checker, vp));
  si->setPropagationStepSize(op.propagation_step);
  si->setMinMaxControlDuration(op.min_control_steps, op.max_control_steps);
  // RRT steers towards each sample with the best of several random controls (OMPL's default is
  // one), which helps it markedly on this nonholonomic system.
  const unsigned tries = op.directed_control_tries;
  si->setDirectedControlSamplerAllocator([tries](const oc::SpaceInformation* s) {
    return std::make_shared<oc::SimpleDirectedControlSampler>(s, tries);
  });
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space);
  write(start.get(), {slot_root, 0.0});  // OMPL grows from the slot root, as the CL-RRT
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<PoseGoal>(si, truck_target, vp, op.goal));

  ob::PlannerPtr planner;
  switch (kind) {
    case OmplPeerKind::Rrt: {
      auto p = std::make_shared<oc::RRT>(si);
      p->setGoalBias(op.goal_bias);
      p->setIntermediateStates(op.rrt_intermediate_states);
      planner = p;
      break;
    }
    case OmplPeerKind::Kpiece1: {
      auto p = std::make_shared<oc::KPIECE1>(si);
      p->setGoalBias(op.goal_bias);
      planner = p;
      break;
    }
    case OmplPeerKind::Sst: {
      auto p = std::make_shared<oc::SST>(si);
      p->setGoalBias(op.goal_bias);
      p->setSelectionRadius(op.sst_selection_radius);
      p->setPruningRadius(op.sst_pruning_radius);
      planner = p;
      break;
    }
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  // Stop at the first exact solution (SST would otherwise keep improving until the budget ends),
  // so every planner is timed to its first solution as CL-RRT is to its Sol_max / TS_max rule.
  ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::PlannerTerminationCondition([&] { return stop.stop_requested(); }),
      ob::exactSolnPlannerTerminationCondition(pdef));
  const ob::PlannerStatus st = planner->solve(ptc);
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  res.stats.nodes = static_cast<int>(data.numVertices());
  res.stats.trees = 1;
  if (st != ob::PlannerStatus::EXACT_SOLUTION) {
    res.status = stop.stopped_status();
    return res;
  }
  auto* path = pdef->getSolutionPath()->as<oc::PathControl>();
  // Gear of each control segment before interpolation splits it into propagation steps.
  std::vector<double> seg_gear;
  std::vector<std::size_t> seg_steps;
  for (std::size_t i = 0; i < path->getControlCount(); ++i) {
    seg_gear.push_back(
        path->getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values[1]);
    seg_steps.push_back(static_cast<std::size_t>(
        std::max(1.0, std::round(path->getControlDuration(i) / op.propagation_step))));
  }
  path->interpolate();
  std::vector<Vehicle5> states;
  for (std::size_t i = 0; i < path->getStateCount(); ++i) states.push_back(read(path->getState(i)));
  std::vector<Direction> step_dir;  // direction (as grown from the slot) of the step into i+1
  for (std::size_t k = 0; k < seg_gear.size(); ++k)
    for (std::size_t j = 0; j < seg_steps[k]; ++j)
      step_dir.push_back(seg_gear[k] >= 0.0 ? Direction::Forward : Direction::Reverse);
  step_dir.resize(states.size() > 0 ? states.size() - 1 : 0,
                  step_dir.empty() ? Direction::Forward : step_dir.back());
  // Driving order: reversed, each motion driven in the opposite direction (the model is
  // driftless, so the reversed motion retraces the same poses).
  double length = 0.0;
  for (std::size_t i = states.size(); i-- > 1;) {
    const Direction d =
        step_dir[i - 1] == Direction::Forward ? Direction::Reverse : Direction::Forward;
    if (res.maneuvers.empty() || res.maneuvers.back().direction != d) {
      ClRrtManeuver m;
      m.direction = d;
      m.states.push_back(states[i].s);
      m.steering.push_back(states[i].alpha);
      res.maneuvers.push_back(std::move(m));
    }
    res.maneuvers.back().states.push_back(states[i - 1].s);
    res.maneuvers.back().steering.push_back(states[i].alpha);
    length += std::hypot(states[i].s.x - states[i - 1].s.x, states[i].s.y - states[i - 1].s.y);
  }
  const TruckAxleState& first = states.back().s;
  const TrailerAxleState ft = to_trailer_axle(first, vp);
  res.start_error_distance = std::hypot(ft.x - pb.truck_target.x, ft.y - pb.truck_target.y);
  res.start_error_beta = std::abs(wrap_angle(first.beta - truck_target.beta));
  res.start_error_delta = std::abs(wrap_angle(first.delta - truck_target.delta));
  res.stats.cost =
      length + op.k_ang * (res.start_error_beta + res.start_error_delta) +
      op.k_c * static_cast<double>(res.maneuvers.size() > 0 ? res.maneuvers.size() - 1 : 0);
  res.stats.cost_before_optimization = res.stats.cost;
  res.stats.solutions = 1;
  res.status = PlanStatus::Solved;
  return res;
}

}  // namespace dockpilot
