#include "dockpilot/planning/IamPlanner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "dockpilot/model/KinematicModel.hpp"
#include "dockpilot/planning/EndpointCheck.hpp"

namespace dockpilot {

namespace {

constexpr double kPi = std::numbers::pi;

double sinc(double x) {
  return std::abs(x) < 1e-6 ? 1.0 - x * x / 6.0 : std::sin(x) / x;
}

// Exact constant-curvature step of the truck-axle form over signed distance ds.
TruckAxleState arc_step(const TruckAxleState& s, double K, double ds, const HitchAngleSolution& h) {
  const double dbeta = K * ds;
  const double half = 0.5 * dbeta;
  TruckAxleState o;
  o.beta = s.beta + dbeta;
  o.x = s.x + ds * sinc(half) * std::cos(s.beta + half);
  o.y = s.y + ds * sinc(half) * std::sin(s.beta + half);
  const double g = h.propagate(s.beta - s.delta, K, ds);
  o.delta = o.beta - g;
  return o;
}

struct Trace {
  std::vector<TruckAxleState> states;  // states[0] = start
  std::vector<double> arc;             // [m] >= 0 from the start
  std::vector<double> K;               // curvature of the piece leading to the sample
};

void append_arc(Trace& tr, double K, double length, double sign, double ds,
                const HitchAngleSolution& h) {
  if (length <= 0.0) return;
  const int n = std::max(1, static_cast<int>(std::ceil(length / ds - 1e-9)));
  const double step = length / n;
  for (int i = 0; i < n; ++i) {
    tr.states.push_back(arc_step(tr.states.back(), K, sign * step, h));
    tr.arc.push_back(tr.arc.back() + step);
    tr.K.push_back(K);
  }
}

struct Checker {
  const StateValidityChecker& c;
  const VehicleParams& vp;
  int* count;
  // Static swept checks at spacing check_ds from sample `from` to the end, and the hitch bound
  // on every sample.
  bool ok(const Trace& tr, double check_ds, std::size_t from = 0) const {
    std::size_t last = from;
    for (std::size_t i = from; i < tr.states.size(); ++i)
      if (std::abs(wrap_angle(tr.states[i].beta - tr.states[i].delta)) > vp.gamma_max) return false;
    for (std::size_t i = from + 1; i < tr.states.size(); ++i) {
      if (tr.arc[i] - tr.arc[last] < check_ds && i + 1 < tr.states.size()) continue;
      ++*count;
      if (!c.is_motion_valid(tr.states[last], 0.0, tr.states[i], 0.0)) return false;
      last = i;
    }
    return true;
  }
};

}  // namespace

IamPlanner::IamPlanner(const VehicleParams& vehicle, IamParams params)
    : vehicle_(vehicle), params_(params), hitch_(vehicle) {
  alpha_plan_ = params_.alpha_plan > 0.0
                    ? params_.alpha_plan
                    : KinematicModel(vehicle).equilibrium_steering(vehicle.gamma_max);
  alpha_plan_ = std::min(alpha_plan_, vehicle.alpha_max);
}

double IamPlanner::k4_max(double w_park, double w_truck, double h_park) {
  return std::abs((w_park - w_truck) /
                  (0.25 * (w_park * w_park - w_truck * w_truck) + h_park * h_park));
}

double IamPlanner::escape_length(double K) const {
  const double l = vehicle_.L1 + vehicle_.L2 - vehicle_.H;
  const double k = std::abs(K);
  if (k < 1e-9) return l;
  const double a = k * l;
  return a >= 1.0 ? kPi / (2.0 * k) : std::asin(a) / k;
}

double IamPlanner::k3_max() const {
  return std::tan(alpha_plan_) / vehicle_.L2;
}

std::vector<IamPlanner::TwoArcSolution> IamPlanner::solve_two_arcs(const TruckAxleState& from,
                                                                   const TruckAxleState& to,
                                                                   int* evaluations) const {
  const double kmax = k3_max();
  const double dbeta = wrap_angle(to.beta - from.beta);
  const double g0 = from.beta - from.delta;
  const double g_target = to.beta - to.delta;
  const double D = std::hypot(to.x - from.x, to.y - from.y) + 5.0;
  int evals = 0;

  // Closed-form part: given (K1, s1), M2 must turn the rest of the heading and its chord must
  // point along the mean heading of M2. Residuals: the position across that chord, and the
  // hitch angle at P2. `pen` > 0 marks a violated bound.
  struct Eval {
    double perp = 0.0, eg = 0.0, pen = 0.0, K2 = 0.0, s2 = 0.0;
  };
  auto eval = [&](double K1, double s1) {
    ++evals;
    Eval e;
    if (s1 < 0.0) e.pen += -s1 / D;
    if (std::abs(K1) > kmax) e.pen += (std::abs(K1) - kmax) / kmax;
    const double s1c = std::max(s1, 0.0);
    const double K1c = std::clamp(K1, -kmax, kmax);
    const double th1 = K1c * s1c;
    const double b1 = from.beta + th1;
    const double c1 = s1c * sinc(0.5 * th1);
    const double rx = to.x - from.x - c1 * std::cos(from.beta + 0.5 * th1);
    const double ry = to.y - from.y - c1 * std::sin(from.beta + 0.5 * th1);
    const double th2 = dbeta - th1;
    const double m = b1 + 0.5 * th2;
    const double along = rx * std::cos(m) + ry * std::sin(m);
    e.perp = -rx * std::sin(m) + ry * std::cos(m);
    if (along <= 1e-6) {
      e.pen += 1.0 + (1e-6 - along) / D;
      return e;
    }
    // No loops: each arc turns by at most pi (a driver never circles to reach P2).
    if (std::abs(th1) > kPi) e.pen += (std::abs(th1) - kPi) / kPi;
    if (std::abs(th2) > kPi) e.pen += (std::abs(th2) - kPi) / kPi;
    e.s2 = along / sinc(0.5 * th2);
    e.K2 = th2 / e.s2;
    if (std::abs(e.K2) > kmax) e.pen += (std::abs(e.K2) - kmax) / kmax;
    if (e.pen > 0.0) return e;
    const double g1 = hitch_.propagate(g0, K1c, s1c);
    const double g2 = hitch_.propagate(g1, e.K2, e.s2);
    e.eg = wrap_angle(g2 - g_target);
    return e;
  };
  auto cost = [&](double K1, double s1) {
    const Eval e = eval(K1, s1);
    if (e.pen > 0.0) return 1e3 * (1.0 + e.pen) + e.perp * e.perp;
    return e.perp * e.perp + e.eg * e.eg;
  };

  std::vector<TwoArcSolution> out;
  const std::array<double, 3> k_starts{0.0, -0.6, 0.6};
  const std::array<double, 3> s_starts{0.5, 0.2, 0.8};
  for (double ks : k_starts) {
    if (static_cast<int>(out.size()) >= params_.max_solutions_tried) break;
    for (double ss : s_starts) {
      if (static_cast<int>(out.size()) >= params_.max_solutions_tried) break;
      // Nelder-Mead in normalised coordinates u = (K1 / kmax, s1 / D).
      std::array<std::array<double, 2>, 3> x{{{ks, ss}, {ks + 0.2, ss}, {ks, ss + 0.15}}};
      std::array<double, 3> f{};
      auto F = [&](const std::array<double, 2>& u) { return cost(u[0] * kmax, u[1] * D); };
      for (int i = 0; i < 3; ++i) f[i] = F(x[i]);
      int n = 3;
      while (n < params_.nm_max_evals) {
        // order
        std::array<int, 3> idx{0, 1, 2};
        std::sort(idx.begin(), idx.end(), [&](int a, int b) { return f[a] < f[b]; });
        auto xs = x;
        auto fs = f;
        for (int i = 0; i < 3; ++i) {
          x[i] = xs[idx[i]];
          f[i] = fs[idx[i]];
        }
        if (f[0] < 1e-16) break;
        const double size = std::max(std::abs(x[1][0] - x[0][0]) + std::abs(x[1][1] - x[0][1]),
                                     std::abs(x[2][0] - x[0][0]) + std::abs(x[2][1] - x[0][1]));
        if (size < 1e-10) break;
        const std::array<double, 2> c{0.5 * (x[0][0] + x[1][0]), 0.5 * (x[0][1] + x[1][1])};
        auto along = [&](double t) {
          return std::array<double, 2>{c[0] + t * (x[2][0] - c[0]), c[1] + t * (x[2][1] - c[1])};
        };
        const auto xr = along(-1.0);
        const double fr = F(xr);
        ++n;
        if (fr < f[0]) {
          const auto xe = along(-2.0);
          const double fe = F(xe);
          ++n;
          if (fe < fr) {
            x[2] = xe;
            f[2] = fe;
          } else {
            x[2] = xr;
            f[2] = fr;
          }
        } else if (fr < f[1]) {
          x[2] = xr;
          f[2] = fr;
        } else {
          const bool outside = fr < f[2];
          const auto xc = along(outside ? -0.5 : 0.5);
          const double fc = F(xc);
          ++n;
          if (fc < std::min(fr, f[2])) {
            x[2] = xc;
            f[2] = fc;
          } else {
            for (int i = 1; i < 3; ++i) {
              x[i] = {x[0][0] + 0.5 * (x[i][0] - x[0][0]), x[0][1] + 0.5 * (x[i][1] - x[0][1])};
              f[i] = F(x[i]);
              ++n;
            }
          }
        }
      }
      int best = 0;
      for (int i = 1; i < 3; ++i)
        if (f[i] < f[best]) best = i;
      double K1 = x[best][0] * kmax, s1 = x[best][1] * D;
      Eval e = eval(K1, s1);
      if (e.pen > 0.0 || std::abs(e.perp) > 0.5 || std::abs(e.eg) > 0.2) continue;
      // Newton polish on r = (perp, eg) with a forward-difference Jacobian.
      for (int it = 0; it < params_.newton_iterations; ++it) {
        if (std::abs(e.perp) < 1e-9 && std::abs(e.eg) < 1e-10) break;
        const double hk = 1e-7 * kmax, hs = 1e-7 * D;
        const Eval ek = eval(K1 + hk, s1), es = eval(K1, s1 + hs);
        const double a = (ek.perp - e.perp) / hk, b = (es.perp - e.perp) / hs;
        const double c = (ek.eg - e.eg) / hk, d = (es.eg - e.eg) / hs;
        const double det = a * d - b * c;
        if (!std::isfinite(det) || std::abs(det) < 1e-14) break;
        const double dK = (d * e.perp - b * e.eg) / det;
        const double ds = (-c * e.perp + a * e.eg) / det;
        const Eval en = eval(K1 - dK, s1 - ds);
        if (en.pen > 0.0 || en.perp * en.perp + en.eg * en.eg >= e.perp * e.perp + e.eg * e.eg)
          break;
        K1 -= dK;
        s1 -= ds;
        e = en;
      }
      if (e.pen > 0.0 || std::abs(e.perp) > params_.tol_position ||
          std::abs(e.eg) > params_.tol_angle)
        continue;
      TwoArcSolution sol;
      sol.ok = true;
      sol.K1 = K1;
      sol.s1 = s1;
      sol.K2 = e.K2;
      sol.s2 = e.s2;
      sol.e_pos = std::abs(e.perp);
      sol.e_gamma = std::abs(e.eg);
      bool dup = false;
      for (const auto& o : out)
        if (std::abs(o.K1 - K1) < 1e-4 && std::abs(o.s1 - s1) < 1e-2) dup = true;
      if (!dup) out.push_back(sol);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const TwoArcSolution& a, const TwoArcSolution& b) {
    return a.s1 + a.s2 < b.s1 + b.s2;
  });
  if (evaluations) *evaluations += evals;
  for (auto& s : out) s.evaluations = evals;
  return out;
}

Plan IamPlanner::plan(const PlanningRequest& req, PlannerData* /*data: IAM has none*/) const {
  Plan result;
  result.planner = name();
  result.vehicle = vehicle_;
  result.stats.mu_l = std::nan("");
  result.stats.rho_obs = std::nan("");
  const ParkingSlot* slot = find_slot(req.scenario, req.target_slot);
  if (!slot) {
    result.status = PlanStatus::InvalidInput;
    return result;
  }
  PlanStats& st = result.stats;
  Checker chk{req.checker, vehicle_, &st.collision_checks};

  const TruckAxleState start = to_truck_axle(req.start, vehicle_);
  const double psi = slot->pose.yaw;
  const TruckAxleState goal =
      to_truck_axle(TrailerAxleState{psi, psi, slot->pose.x, slot->pose.y}, vehicle_);
  const PlanStatus ends =
      check_endpoints(req.checker, vehicle_, start, goal, &st.collision_checks);
  if (ends != PlanStatus::Solved) {
    result.status = ends;
    return result;
  }

  const double entrance = slot->depth - slot->back_offset;  // along psi from the pose
  const double k4max = k4_max(slot->width, vehicle_.truck.width, slot->depth);
  const double k3max = k3_max();
  const Workspace& ws = req.scenario.workspace;
  const double max_turn_len = std::max(10.0, std::hypot(ws.x_max - ws.x_min, ws.y_max - ws.y_min));
  const double ds = params_.sample_ds;
  const double escape_max = slot->depth + vehicle_.L1 + vehicle_.L2 + 10.0;

  bool any_escape = false;
  bool stopped = false;
  struct Best {
    bool ok = false;
    double cost = std::numeric_limits<double>::infinity();
    Trace rev;  // M4 + M3 from the slot (planning time)
    Trace fwd;  // M1 + M2 from the truck (driving order)
    double err = 0.0;
  } best;

  for (double sigma : {1.0, -1.0}) {
    const double beta2 = psi + sigma * kPi / 2.0;
    bool side_done = false;
    for (int i4 = 0; i4 < params_.k4_levels && !side_done; ++i4) {
      if (req.stop.stop_requested()) {
        stopped = true;
        break;
      }
      const double K4 =
          sigma * k4max *
          (params_.k4_levels > 1 ? 1.0 - static_cast<double>(i4) / (params_.k4_levels - 1) : 1.0);
      // M4: forward out of the slot until the trailer bumper has crossed the entrance.
      Trace m4;
      m4.states.push_back(goal);
      m4.arc.push_back(0.0);
      m4.K.push_back(K4);
      double crossed_at = -1.0;
      while (m4.arc.back() < escape_max) {
        append_arc(m4, K4, ds, 1.0, ds, hitch_);
        const TrailerAxleState t = to_trailer_axle(m4.states.back(), vehicle_);
        const double bx = t.x - vehicle_.trailer.rear_overhang * std::cos(t.delta);
        const double by = t.y - vehicle_.trailer.rear_overhang * std::sin(t.delta);
        const double a = (bx - slot->pose.x) * std::cos(psi) + (by - slot->pose.y) * std::sin(psi);
        if (crossed_at < 0.0 && a >= entrance) crossed_at = m4.arc.back();
        if (crossed_at >= 0.0 && m4.arc.back() >= crossed_at + params_.escape_margin) break;
      }
      // (4.6) escape_length(K4) is only a lower bound of this run, see the class comment.
      if (crossed_at < 0.0 || !chk.ok(m4, params_.check_ds)) continue;
      any_escape = true;
      // As in Figure 4.3, the first collision-free escape is kept: K3 (not K4) is the fallback.
      side_done = true;
      const TruckAxleState p3 = m4.states.back();
      const double turn = sigma * wrap_angle(beta2 - p3.beta);
      if (turn <= 0.0) continue;
      // M3 levels.
      double K3 = k3max;
      bool found = false;
      for (int i3 = 0; i3 < params_.k3_max_levels; ++i3, K3 *= params_.k3_factor) {
        if (req.stop.stop_requested()) {
          stopped = true;
          break;
        }
        const double L3 = turn / K3;
        if (L3 > max_turn_len) break;
        ++st.iterations;
        Trace rev = m4;
        const std::size_t m3_from = rev.states.size() - 1;
        append_arc(rev, sigma * K3, L3, 1.0, ds, hitch_);
        if (!chk.ok(rev, params_.check_ds, m3_from)) continue;
        const TruckAxleState p2 = rev.states.back();
        const auto sols = solve_two_arcs(start, p2, &st.evaluations);
        int tried = 0;
        for (const auto& s : sols) {
          if (tried++ >= params_.max_solutions_tried) break;
          Trace fwd;
          fwd.states.push_back(start);
          fwd.arc.push_back(0.0);
          fwd.K.push_back(s.K1);
          append_arc(fwd, s.K1, s.s1, 1.0, ds, hitch_);
          append_arc(fwd, s.K2, s.s2, 1.0, ds, hitch_);
          if (!chk.ok(fwd, params_.check_ds)) continue;
          const double cost = fwd.arc.back() + rev.arc.back() + 5.0;
          if (cost < best.cost) {
            best.ok = true;
            best.cost = cost;
            best.rev = rev;
            best.fwd = fwd;
            best.err = std::hypot(s.e_pos, s.e_gamma);
          }
          found = true;
          break;
        }
        if (found) break;
      }
      if (stopped) break;
    }
    if (stopped) break;
  }

  if (!best.ok) {
    result.status = stopped ? req.stop.stopped_status()
                            : (any_escape ? PlanStatus::NoSolution : PlanStatus::NoEscape);
    return result;
  }
  // Assemble in driving order: forward M1 + M2, then reverse M3 + M4 (planning trace reversed).
  Maneuver f;
  f.direction = Direction::Forward;
  for (std::size_t i = 0; i < best.fwd.states.size(); ++i) {
    // A sample's curvature is that of the piece leaving it (the junction takes M2's).
    const double K = i + 1 < best.fwd.K.size() ? best.fwd.K[i + 1] : best.fwd.K.back();
    f.samples.push_back(make_sample(best.fwd.states[i], vehicle_, best.fwd.arc[i], K));
  }
  Maneuver r;
  r.direction = Direction::Reverse;
  const double Lr = best.rev.arc.back();
  for (std::size_t k = best.rev.states.size(); k-- > 0;) {
    // Driving the planning trace backwards: sample k is reached by the piece leading to it in
    // planning time, which now leaves it.
    const double K = best.rev.K[k];
    r.samples.push_back(make_sample(best.rev.states[k], vehicle_, Lr - best.rev.arc[k], K));
  }
  r.samples.back() = make_sample(goal, vehicle_, Lr, best.rev.K.front());
  result.maneuvers = {std::move(f), std::move(r)};
  result.status = PlanStatus::Solved;
  st.cost = result.path_cost();
  st.final_error = best.err;
  return result;
}

}  // namespace dockpilot
