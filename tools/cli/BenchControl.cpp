// dockpilot bench control: reproduces the path-following benchmarks of the thesis (Table 6.8,
// the stability sweeps of Table 5.3, the robustness study of Fig. 5.12/5.13) on the kinematic
// plant and on PlantOptions::lagged(), prints them beside the thesis figures and optionally
// writes JSON (api/schemas/bench_control.schema.json) and the reverse region-of-attraction SVG.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "ArgCursor.hpp"
#include "BenchControlBound.hpp"
#include "Commands.hpp"
#include "dockpilot/control/BenchmarkGains.hpp"
#include "dockpilot/control/ClosedLoopSimulator.hpp"
#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"
#include "io/SvgWriter.hpp"

namespace dockpilot::cli {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------------------------
// Set-ups

enum class PlantKind { Kinematic, Lagged };
const char* plant_name(PlantKind k) {
  return k == PlantKind::Kinematic ? "kinematic" : "lagged";
}
PlantOptions plant_options(PlantKind k) {
  return k == PlantKind::Kinematic ? PlantOptions{} : PlantOptions::lagged();
}

// Thesis targets of one Table 6.8 row (negative = no target).
struct Target {
  double t_converge_max = -1.0;
  double mo_max = -1.0;
  double ess_max = -1.0;
  std::string text;
};

struct CaseSpec {
  std::string id;
  std::string description;
  VehicleParams vehicle;
  std::shared_ptr<const ReferencePath> path;
  TruckAxleState start;
  double start_s = 0.0;
  double speed = 0.0;
  double max_time = 0.0;
  bool stop_at_path_end = true;
  std::optional<double> stop_s;
  bool thesis_case = true;  // a Table 6.8 row (else an extra row, no target)
  /// Builds the controller; the second argument is the plant's steering delay (lag time constant
  /// plus dead time) [s], which the reverse stabiliser is told (actuator_delay).
  std::function<std::unique_ptr<PathFollowingController>(const VehicleParams&, double)> make;
  Target target;
};

std::function<std::unique_ptr<PathFollowingController>(const VehicleParams&, double)> reverse_maker(
    ReversePurePursuitLqParams g) {
  return [g](const VehicleParams& v, double actuator_delay) {
    ReversePurePursuitLqParams p = g;
    p.actuator_delay = actuator_delay;
    return std::make_unique<ReversePurePursuitLq>(v, p);
  };
}

std::vector<CaseSpec> table_6_8_cases() {
  std::vector<CaseSpec> cases;
  // Straight reverse (Pradalier set-up).
  for (const double rate : {20.0, 15.0, 10.0}) {
    CaseSpec c;
    c.id = "straight_reverse_rate" + std::to_string(static_cast<int>(rate));
    c.description = "straight, reverse, rate " + std::to_string(static_cast<int>(rate)) + " deg/s";
    c.vehicle.L1 = 1.2;
    c.vehicle.L2 = 1.2;
    c.vehicle.H = -0.45;
    c.vehicle.alpha_rate_max = rate * kDeg;
    c.path = std::make_shared<ReferencePath>(paths::straight(0.0, 0.0, 0.0, 60.0));
    c.start = state_from_path_error(*c.path, 0.0, Direction::Reverse, c.vehicle, 0.0, 0.0, 1.0);
    c.speed = -0.5;
    c.max_time = 60.0 / 0.5 + 60.0;
    const auto g = benchmark_gains::straight_reverse();
    c.make = reverse_maker(g);
    c.target = {-1.0, 0.09, 0.004, "MO<=0.09 ess<=0.004"};
    cases.push_back(std::move(c));
  }
  {
    // Circle reverse (Astolfi set-up): on a CCW circle of radius 25 m, but the vehicle is set
    // up to back along it clockwise (the wrong way round), with zero error relative to that
    // wrong-way motion; it must turn round first.
    CaseSpec c;
    c.id = "circle_reverse";
    c.description = "circle R25, reverse, wrong way round";
    c.vehicle.L1 = 5.0;
    c.vehicle.L2 = 5.0;
    c.vehicle.H = -2.5;
    const double R = 25.0, lap = 2.0 * kPi * R;
    c.start_s = lap;  // one lap of path behind the start: the vehicle first backs the wrong way
    c.path = std::make_shared<ReferencePath>(paths::arc(R, 0.0, kPi / 2, R, 5.0 * lap));
    const PathSample q = c.path->at(c.start_s);
    const ReferencePath wrong = paths::arc(q.x, q.y, q.heading + kPi, -R, 10.0);
    c.start = state_from_path_error(wrong, 0.0, Direction::Reverse, c.vehicle, 0.0, 0.0, 0.0);
    c.speed = -1.0;
    c.max_time = 500.0;
    c.stop_at_path_end = false;
    const auto g = benchmark_gains::circle_reverse();
    c.make = reverse_maker(g);
    // MO_lat by the definition: the start is on the path, so the largest |e_lat| of the
    // whole run, turn-round included (MO_rise, which leaves it out, is printed beside it).
    c.target = {80.0, 9.9, 0.12, "t<=80 MO<=9.9 ess<=0.12"};
    cases.push_back(std::move(c));
  }
  // One lap is measured; the reference continues 20 m along the last circle so the look-ahead
  // at the lap end sees the circuit, not the tangent extension of an open path.
  const double r8 = 20.0, lap8 = 4.0 * kPi * r8;
  const auto eight = std::make_shared<ReferencePath>(paths::figure_eight(r8).with_extension(20.0));
  // Table 6.8 error states P_e = [beta~, delta~, e_lat]. The thesis gives no sign convention; we
  // read e_lat > 0 as to the RIGHT of the path, so positive heading errors (CCW) point towards
  // the path. The "_away" rows (not thesis cases) show the mirror reading (e_lat > 0 left,
  // heading errors pointing away from the path), which is harder.
  struct E {
    std::string id;
    double b, d, e, t;
    bool forward;
  };
  const std::vector<E> eights = {{"figure8_reverse_a", 0.1, 0.3, 0.42, 11.8, false},
                                 {"figure8_reverse_b", 0.1, 0.1, 1.0, 8.2, false},
                                 {"figure8_forward", kPi / 6, 0.0, 3.0, 8.6, true}};
  // Readings of P_e (the thesis gives no sign convention): the thesis rows (e_lat to the right,
  // outside the first circle, heading errors towards the path); "_away" (mirror: e_lat inside,
  // heading errors away from the path); "_inside" (e_lat inside the first circle, heading errors
  // towards the path; the mirror image of starting on the other lobe). These take the heading
  // errors relative to the path's body heading (gamma_0 = beta~ - delta~); the "_eq" rows take
  // them relative to the reference attitude instead (state_from_attitude_error: gamma_0 =
  // gamma_e + beta~ - delta~, gamma_e the equilibrium hitch of the first circle).
  struct Reading {
    const char* suffix;
    double side;     // e_lat = side * P_e's e_lat (> 0 left, inside the first circle)
    double heading;  // heading errors = heading * P_e's (> 0 CCW)
    bool attitude;   // relative to the reference attitude
    bool reverse_only;
  };
  const Reading readings[] = {{"", -1.0, 1.0, false, false},
                              {"_away", 1.0, 1.0, false, false},
                              {"_inside", 1.0, -1.0, false, true},
                              {"_eq", -1.0, 1.0, true, false},
                              {"_inside_eq", 1.0, -1.0, true, false}};
  for (const Reading& rd : readings) {
    for (const E& e : eights) {
      if (rd.reverse_only && e.forward) continue;
      const std::string suffix = rd.suffix;
      const bool thesis_row = suffix.empty();
      CaseSpec c;
      c.id = e.id + suffix;
      std::ostringstream d;
      d << "figure eight R20, " << (e.forward ? "forward" : "reverse") << ", P_e = [" << e.b << ", "
        << e.d << ", " << e.e << "]" << suffix;
      c.description = d.str();
      c.path = eight;
      const Direction dir = e.forward ? Direction::Forward : Direction::Reverse;
      c.start = (rd.attitude ? state_from_attitude_error : state_from_path_error)(
          *eight, 0.0, dir, c.vehicle, rd.heading * e.b, rd.heading * e.d, rd.side * e.e);
      c.speed = e.forward ? 1.0 : -1.0;
      c.max_time = lap8 + 60.0;
      c.stop_s = lap8;
      if (e.forward) {
        const auto g = benchmark_gains::figure8_forward();
        c.make = [g](const VehicleParams& v, double) {
          return std::make_unique<ForwardPurePursuit>(v, g);
        };
      } else {
        const auto g = benchmark_gains::figure8_reverse();
        c.make = reverse_maker(g);
      }
      std::ostringstream t;
      t << "t<=" << e.t << (e.forward ? "" : " ess<=0.04");
      if (thesis_row) c.target = {e.t, -1.0, e.forward ? -1.0 : 0.04, t.str()};
      c.thesis_case = thesis_row;
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

struct CaseResult {
  std::string id;
  PlantKind plant;
  SimulationResult sim;
  bool meets = true;
};

SimulationResult run_case(const CaseSpec& c, PlantKind plant, bool record = false) {
  SimulationOptions o;
  o.speed = c.speed;
  o.max_time = c.max_time;
  o.stop_at_path_end = c.stop_at_path_end;
  o.stop_s = c.stop_s;
  o.start_s = c.start_s;
  o.plant = plant_options(plant);
  o.record_trajectory = record;
  o.max_lateral_error = 60.0;
  const ClosedLoopSimulator sim(c.vehicle, o);
  auto ctl = c.make(c.vehicle, o.plant.steering_lag_tau + o.plant.dead_time);
  return sim.run(*ctl, *c.path, c.start, 0.0);
}

bool meets_target(const CaseSpec& c, const SimulationResult& r) {
  const Target& t = c.target;
  const auto& m = r.metrics;
  if (!c.thesis_case) return true;
  if (r.status != RunStatus::Converged) return false;
  if (t.t_converge_max >= 0.0 && m.t_converge > t.t_converge_max) return false;
  if (t.mo_max >= 0.0 && m.mo_lat > t.mo_max) return false;
  if (t.ess_max >= 0.0 && m.ess_lat > t.ess_max) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Parallel runner (both cores): runs f(i) for i in [0, n).

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& f) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned nt = static_cast<unsigned>(std::min<std::size_t>(hw, std::max<std::size_t>(n, 1)));
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < nt; ++k) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < n; i = next++) f(i);
    });
  }
  for (auto& t : pool) t.join();
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(n == 1 ? a : a + (b - a) * i / (n - 1));
  return v;
}

// ---------------------------------------------------------------------------------------------
// Stability sweeps (Table 5.3)

struct SweepResult {
  std::string id;
  PlantKind plant;
  std::size_t runs = 0;
  std::size_t converged = 0;
  std::size_t jackknife = 0;
  // Reverse only: the starts strictly inside the hitch bound (|gamma_i| < gamma_max); a start on
  // the bound itself counts as a jackknife as soon as the hitch moves outwards.
  std::size_t interior_runs = 0, interior_converged = 0;
  // Reverse only: per (y, delta) cell, converged fraction over gamma (for the SVG).
  std::vector<double> ys, deltas;
  std::vector<double> cell_fraction;  // [iy * n_delta + id]
};

// The S-shaped reference of the sweeps: 30 m straight, a 30 m left arc and a 30 m right arc of
// radius 30 m, 60 m straight (the thesis does not give its S path).
ReferencePath sweep_s_path() {
  return paths::s_shape(30.0, 30.0, 30.0, 60.0);
}

SweepResult forward_sweep(const std::string& id, const ReferencePath& path, PlantKind plant,
                          int n_side) {
  SweepResult r;
  r.id = id;
  r.plant = plant;
  const VehicleParams vp;  // Table 5.1
  const auto ys = linspace(-10.0, 10.0, n_side);
  const auto bs = linspace(-90.0 * kDeg, 90.0 * kDeg, n_side);
  std::vector<int> ok(ys.size() * bs.size(), 0), jk(ok.size(), 0);
  SimulationOptions o;
  o.speed = 1.39;  // section 5.4.1
  o.max_time = path.length() / 1.39 + 60.0;
  o.plant = plant_options(plant);
  o.record_trajectory = false;
  o.start_s = 0.0;
  const ClosedLoopSimulator sim(vp, o);
  parallel_for(ok.size(), [&](std::size_t i) {
    const double y = ys[i / bs.size()], b = bs[i % bs.size()];
    // Truck axle at (0, y) with heading beta, trailer straight behind (gamma = 0).
    const TruckAxleState s0{b, b, 0.0, y};
    ForwardPurePursuit ctl(vp);  // Table 5.2 gains
    const auto res = sim.run(ctl, path, s0, 0.0);
    ok[i] = res.status == RunStatus::Converged;
    jk[i] = res.status == RunStatus::Jackknife;
  });
  r.runs = ok.size();
  for (std::size_t i = 0; i < ok.size(); ++i) {
    r.converged += static_cast<std::size_t>(ok[i]);
    r.jackknife += static_cast<std::size_t>(jk[i]);
  }
  return r;
}

SweepResult reverse_sweep(const std::string& id, const ReferencePath& path, PlantKind plant,
                          int n_side) {
  SweepResult r;
  r.id = id;
  r.plant = plant;
  const VehicleParams vp;  // Table 5.1
  r.ys = linspace(-4.0, 4.0, n_side);
  const auto gs = linspace(-45.0 * kDeg, 45.0 * kDeg, n_side);
  r.deltas = linspace(-60.0 * kDeg, 60.0 * kDeg, n_side);
  const std::size_t ny = r.ys.size(), ng = gs.size(), nd = r.deltas.size();
  std::vector<int> ok(ny * ng * nd, 0), jk(ok.size(), 0);
  SimulationOptions o;
  o.speed = -1.39;  // section 5.4.2
  o.max_time = path.length() / 1.39 + 60.0;
  o.plant = plant_options(plant);
  o.record_trajectory = false;
  o.start_s = 0.0;
  const ClosedLoopSimulator sim(vp, o);
  ReversePurePursuitLqParams g;  // Table 5.2, L_d = 10 m (section 5.4.2)
  parallel_for(ok.size(), [&](std::size_t i) {
    const std::size_t iy = i / (ng * nd), ig = (i / nd) % ng, id = i % nd;
    // Trailer axle at (0, y); trailer heading delta relative to the reference body heading
    // (pi: backing along +x), truck heading delta + gamma.
    const double delta = kPi + r.deltas[id];
    const TrailerAxleState t0{delta + gs[ig], delta, 0.0, r.ys[iy]};
    ReversePurePursuitLq ctl(vp, g);
    const auto res = sim.run(ctl, path, to_truck_axle(t0, vp), 0.0);
    ok[i] = res.status == RunStatus::Converged;
    jk[i] = res.status == RunStatus::Jackknife;
  });
  r.runs = ok.size();
  r.cell_fraction.assign(ny * nd, 0.0);
  for (std::size_t i = 0; i < ok.size(); ++i) {
    r.converged += static_cast<std::size_t>(ok[i]);
    r.jackknife += static_cast<std::size_t>(jk[i]);
    const std::size_t iy = i / (ng * nd), ig = (i / nd) % ng, id = i % nd;
    if (std::abs(gs[ig]) < vp.gamma_max - 1e-9) {
      ++r.interior_runs;
      r.interior_converged += static_cast<std::size_t>(ok[i]);
    }
    r.cell_fraction[iy * nd + id] += ok[i] / static_cast<double>(ng);
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Robustness (Fig. 5.12 / 5.13)

// One set-up of the study: plant, reference-hitch limit and the (5.15) gains of the adaptive Q.
struct RobustnessConfig {
  std::string id;
  PlantKind plant;
  double gamma_ref_fraction;         // 0.8: DockPilot's cascade; 1: the thesis cascade (bound only)
  ReversePurePursuitLqParams gains;  // (5.15) gains of the adaptive run; L_d is fixed at 8 m
  std::string text;
};

// (5.15) re-fitted by the thesis' own procedure (section 5.2.2) on the lagged plant with the
// thesis cascade: k_L so that Q_l + k_L L_d reaches the best constant Q of the smallest error
// (12 at e_lat0 = 1.5 m, so Q_u = 11 binds), k_P so that Q at the largest error (4 m) starts
// near the stable bound of constant Q there (5.0); k_gamma, Q_l, Q_u of Table 5.2.
ReversePurePursuitLqParams refitted_q_schedule() {
  ReversePurePursuitLqParams g;
  g.k_L = 1.4;
  g.k_p = 1.8;
  return g;
}

std::vector<RobustnessConfig> robustness_configs() {
  const ReversePurePursuitLqParams t52;  // Table 5.2
  const auto refit = refitted_q_schedule();
  return {
      {"product_table52", PlantKind::Kinematic, 0.8, t52,
       "DockPilot cascade (gamma_ref <= 0.8 gamma_max), (5.15) with Table 5.2 gains"},
      {"product_table52", PlantKind::Lagged, 0.8, t52,
       "DockPilot cascade (gamma_ref <= 0.8 gamma_max), (5.15) with Table 5.2 gains"},
      {"thesis_table52", PlantKind::Kinematic, 1.0, t52,
       "thesis cascade (gamma_ref limited by the 45 deg bound only), Table 5.2 gains"},
      {"thesis_table52", PlantKind::Lagged, 1.0, t52,
       "thesis cascade (gamma_ref limited by the 45 deg bound only), Table 5.2 gains"},
      {"thesis_refit", PlantKind::Kinematic, 1.0, refit,
       "thesis cascade, (5.15) re-fitted: k_L 1.4, k_P 1.8 (k_gamma, Q_l, Q_u of Table 5.2)"},
      {"thesis_refit", PlantKind::Lagged, 1.0, refit,
       "thesis cascade, (5.15) re-fitted: k_L 1.4, k_P 1.8 (k_gamma, Q_l, Q_u of Table 5.2)"},
  };
}

struct RobustnessRow {
  double e0 = 0.0;
  bool adaptive_converged = false;
  double adaptive_iae = 0.0;
  std::vector<double> qs;
  std::vector<int> q_converged;
  std::vector<double> q_iae;
};

double robustness_run(double e0, std::optional<double> q, const RobustnessConfig& cfg,
                      bool* converged) {
  const VehicleParams vp;
  static const ReferencePath path = paths::straight(0.0, 0.0, 0.0, 100.0);
  SimulationOptions o;
  o.speed = -1.39;
  o.max_time = 100.0 / 1.39 + 60.0;
  o.plant = plant_options(cfg.plant);
  o.record_trajectory = false;
  o.start_s = 0.0;
  ReversePurePursuitLqParams g = cfg.gains;  // L_d = 8 m (section 5.4.2)
  g.L_l = g.L_u = 8.0;
  g.gamma_ref_fraction = cfg.gamma_ref_fraction;
  g.constant_q = q;
  // The thesis set-up: the stabiliser is not told the actuator delay (no bandwidth cap on Q).
  ReversePurePursuitLq ctl(vp, g);
  const auto s0 = state_from_path_error(path, 0.0, Direction::Reverse, vp, 0.0, 0.0, e0);
  const auto res = ClosedLoopSimulator(vp, o).run(ctl, path, s0, 0.0);
  *converged = res.status == RunStatus::Converged;
  return res.metrics.iae_lat;
}

std::vector<RobustnessRow> robustness_study(const RobustnessConfig& cfg, double q_step) {
  std::vector<RobustnessRow> rows;
  for (const double e0 : {1.5, 2.0, 2.5, 3.0, 3.5, 4.0}) {
    RobustnessRow r;
    r.e0 = e0;
    for (double q = 0.1; q <= 12.0 + 1e-9; q += q_step) r.qs.push_back(std::round(q * 100) / 100);
    rows.push_back(r);
  }
  const std::size_t nq = rows.front().qs.size();
  std::vector<double> iae(rows.size() * (nq + 1));
  std::vector<int> ok(iae.size());
  parallel_for(iae.size(), [&](std::size_t i) {
    const std::size_t ir = i / (nq + 1), iq = i % (nq + 1);
    bool c = false;
    const std::optional<double> q =
        iq == nq ? std::nullopt : std::optional<double>(rows[ir].qs[iq]);
    iae[i] = robustness_run(rows[ir].e0, q, cfg, &c);
    ok[i] = c;
  });
  for (std::size_t ir = 0; ir < rows.size(); ++ir) {
    auto& r = rows[ir];
    for (std::size_t iq = 0; iq < nq; ++iq) {
      r.q_iae.push_back(iae[ir * (nq + 1) + iq]);
      r.q_converged.push_back(ok[ir * (nq + 1) + iq]);
    }
    r.adaptive_iae = iae[ir * (nq + 1) + nq];
    r.adaptive_converged = ok[ir * (nq + 1) + nq];
  }
  return rows;
}

// ---------------------------------------------------------------------------------------------
// Output

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v) || v < 0.0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

std::string roa_svg(const std::vector<const SweepResult*>& sweeps) {
  const double panel_w = 460, panel_h = 380, pad = 60;
  svg::SvgDocument doc(pad + sweeps.size() * (panel_w + pad), panel_h + 2 * pad);
  doc.background("#ffffff");
  double x0 = pad;
  for (const SweepResult* s : sweeps) {
    svg::PlotPanel p;
    p.area = {x0 - 40, 20, panel_w + 40, panel_h + 60};
    p.title = std::string("reverse region of attraction, ") + s->id + " (" + plant_name(s->plant) +
              "): share of gamma_i converged";
    p.x_label = "initial trailer heading error delta_i [deg]";
    p.y_label = "initial lateral error y_i [m]";
    p.bounds = svg::Bounds{-65.0, -4.5, 65.0, 4.5};
    p.legend = false;
    const svg::ViewTransform view = p.draw(doc);
    const std::size_t nd = s->deltas.size(), ny = s->ys.size();
    const double dd = nd > 1 ? (s->deltas[1] - s->deltas[0]) / kDeg : 10.0;
    const double dy = ny > 1 ? s->ys[1] - s->ys[0] : 1.0;
    for (std::size_t iy = 0; iy < ny; ++iy) {
      for (std::size_t id = 0; id < nd; ++id) {
        const double f = s->cell_fraction[iy * nd + id];
        const double cx = s->deltas[id] / kDeg, cy = s->ys[iy];
        const svg::Vec2 a = view.to_screen({cx - dd / 2, cy + dy / 2});
        const svg::Vec2 b = view.to_screen({cx + dd / 2, cy - dy / 2});
        // White (none converged) to green (all converged).
        const int g = static_cast<int>(std::lround(255 - 120 * f));
        const int rb = static_cast<int>(std::lround(255 - 200 * f));
        char col[16];
        std::snprintf(col, sizeof col, "#%02x%02x%02x", rb, g, rb);
        doc.rect({a.x, a.y, b.x - a.x, b.y - a.y}, svg::Style::filled(col, "#dddddd", 0.5));
      }
    }
    x0 += panel_w + pad;
  }
  return doc.str();
}

// Fig. 5.12 style: per set-up, IAE_lat over constant Q for each e_lat0 (stable Q only, solid)
// and the adaptive Q's IAE_lat as a dashed level in the same colour.
std::string robustness_svg(
    const std::vector<std::pair<RobustnessConfig, std::vector<RobustnessRow>>>& studies) {
  const double panel_w = 460, panel_h = 330, pad = 30;
  const std::size_t cols = 2, rows_n = (studies.size() + cols - 1) / cols;
  svg::SvgDocument doc(cols * (panel_w + pad) + pad, rows_n * (panel_h + pad) + pad);
  doc.background("#ffffff");
  const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
  for (std::size_t k = 0; k < studies.size(); ++k) {
    const auto& [cfg, rows] = studies[k];
    svg::PlotPanel p;
    p.area = {pad + (k % cols) * (panel_w + pad), pad + (k / cols) * (panel_h + pad), panel_w,
              panel_h};
    p.title = cfg.id + " (" + plant_name(cfg.plant) + "): IAE_lat, constant Q vs adaptive (dashed)";
    p.x_label = "constant Q [-]";
    p.y_label = "IAE_lat [m s]";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      svg::Series c;
      char name[32];
      std::snprintf(name, sizeof name, "e_lat0 %.1f m", r.e0);
      c.name = name;
      c.colour = colours[i % 6];
      for (std::size_t j = 0; j < r.qs.size(); ++j) {
        c.points.push_back({r.qs[j], r.q_converged[j] ? r.q_iae[j] : NAN});
      }
      p.series.push_back(c);
      if (r.adaptive_converged) {
        svg::Series a;
        a.name = "";
        a.colour = c.colour;
        a.dash = "5,4";
        a.width = 1.0;
        a.points = {{r.qs.front(), r.adaptive_iae}, {r.qs.back(), r.adaptive_iae}};
        p.series.push_back(a);
      }
    }
    p.draw(doc);
  }
  return doc.str();
}

void print_usage() {
  std::fprintf(stderr,
               "usage: dockpilot bench control [--json PATH] [--svg PATH] [--robustness-svg PATH]\n"
               "                               [--quick] [--only WHAT]\n"
               "  --json PATH  write the figures as JSON (api/schemas/bench_control.schema.json)\n"
               "  --svg PATH   write the reverse region of attraction (y_i vs delta_i) as SVG\n"
               "  --robustness-svg PATH  write the robustness study (Fig. 5.12 style) as SVG\n"
               "  --quick      coarse sweeps and robustness grid (for smoke tests)\n"
               "  --only WHAT  run only cases, sweeps, robustness or bounds\n");
}

bool write_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) return false;
    f << text;
    if (!f.good()) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace

int run_bench_control(const std::vector<std::string>& args) {
  std::optional<std::string> json_path, svg_path, rob_svg_path;
  bool quick = false;
  std::string only;  // empty: everything
  const int rc = parse_arguments("bench control", print_usage, [&] {
    ArgCursor c(args);
    while (c.next()) {
      if (c.is_help()) return print_usage(), false;
      if (c.is("--json") || c.is("--svg") || c.is("--robustness-svg")) {
        auto& slot = c.is("--json") ? json_path : c.is("--svg") ? svg_path : rob_svg_path;
        const std::string option = c.arg();
        slot = c.value();
        if (slot->empty()) throw std::invalid_argument(option + ": missing PATH");
      } else if (c.is("--quick")) {
        quick = true;
      } else if (c.is("--only")) {
        only = c.value();
        if (only != "cases" && only != "sweeps" && only != "robustness" && only != "bounds")
          throw std::invalid_argument("--only: expected cases, sweeps, robustness or bounds");
      } else {
        c.reject();
      }
    }
    return true;
  });
  if (rc >= 0) return rc;

  nlohmann::json out;
  out["cases"] = nlohmann::json::array();
  out["sweeps"] = nlohmann::json::array();
  out["robustness"] = nlohmann::json::array();
  out["definitions"] = {
      {"converged", "|e_lat| < 0.1 m from t_converge to the end of the run"},
      {"ess_lat", "largest |e_lat| over the last 20 % of the run"},
      {"mo_lat",
       "largest |e_lat| after the first crossing of the path (largest |e_lat| when "
       "the start is within 0.05 m of the path)"},
      {"e_lat", "lateral error at the truck rear axle (forward) or trailer axle (reverse)"}};
  bool all_met = true;

  // Table 6.8.
  const auto cases = table_6_8_cases();
  if (only.empty() || only == "cases") {
    std::printf(
        "Table 6.8 benchmark cases (converged: |e_lat| < 0.1 m from t_conv to the end; "
        "ess: max |e_lat| over the last 20 %% of the run)\n");
    std::printf("%-24s %-9s %-13s %7s %7s %7s %7s %8s  %-24s %s\n", "case", "plant", "status",
                "t_conv", "MO_lat", "MO_rise", "ess_lat", "IAE_lat", "thesis target", "meets");
    std::vector<CaseResult> results(cases.size() * 2);
    parallel_for(results.size(), [&](std::size_t i) {
      const PlantKind pk = i % 2 == 0 ? PlantKind::Kinematic : PlantKind::Lagged;
      results[i].id = cases[i / 2].id;
      results[i].plant = pk;
      results[i].sim = run_case(cases[i / 2], pk);
      results[i].meets = meets_target(cases[i / 2], results[i].sim);
    });
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto& r = results[i];
      const auto& m = r.sim.metrics;
      const auto& c = cases[i / 2];
      const bool kin = r.plant == PlantKind::Kinematic;
      if (kin && c.thesis_case && !r.meets) all_met = false;
      const bool judged = kin && c.thesis_case;
      std::printf("%-24s %-9s %-13s %7s %7s %7s %7s %8s  %-24s %s\n", r.id.c_str(),
                  plant_name(r.plant), to_string(r.sim.status), fmt(m.t_converge, 1).c_str(),
                  fmt(m.mo_lat, 3).c_str(), fmt(m.mo_lat_after_rise, 3).c_str(),
                  fmt(m.ess_lat, 4).c_str(), fmt(m.iae_lat, 2).c_str(),
                  judged ? c.target.text.c_str() : (c.thesis_case ? "(no target)" : "(extra row)"),
                  judged ? (r.meets ? "yes" : "NO") : "");
      out["cases"].push_back(
          {{"id", r.id},
           {"plant", plant_name(r.plant)},
           {"status", to_string(r.sim.status)},
           {"converged", r.sim.status == RunStatus::Converged},
           {"t_converge_s", m.converged ? nlohmann::json(m.t_converge) : nlohmann::json(nullptr)},
           {"mo_lat_m", m.mo_lat},
           {"mo_lat_after_rise_m", m.mo_lat_after_rise},
           {"thesis_case", c.thesis_case},
           {"ess_lat_m", m.ess_lat},
           {"iae_lat", m.iae_lat},
           {"mae_lat_m", m.mae_lat},
           {"ef_lat_m", m.ef_lat},
           {"max_abs_gamma_rad", m.max_abs_gamma},
           {"meets_thesis", judged ? nlohmann::json(r.meets) : nlohmann::json(nullptr)}});
    }
    std::fflush(stdout);
  }

  // Sweeps.
  std::vector<SweepResult> sweeps;
  if (only.empty() || only == "sweeps") {
    const int nf = quick ? 10 : 50;  // 50 x 50 per path: 5000 forward runs
    const int nr = quick ? 6 : 20;   // 20^3 per path: 8000 reverse runs each
    const ReferencePath straight = paths::straight(0.0, 0.0, 0.0, 120.0);
    const ReferencePath s_path = sweep_s_path();
    for (const PlantKind pk : {PlantKind::Kinematic, PlantKind::Lagged}) {
      sweeps.push_back(forward_sweep("forward_straight", straight, pk, nf));
      sweeps.push_back(forward_sweep("forward_s", s_path, pk, nf));
      sweeps.push_back(reverse_sweep("reverse_straight", straight, pk, nr));
      sweeps.push_back(reverse_sweep("reverse_s", s_path, pk, nr));
    }
    std::printf(
        "\nStability sweeps (Table 5.3): forward y_i in [-10, 10] m x beta_i in [-90, 90] deg"
        " (v = 1.39 m/s); reverse y_i in [-4, 4] m x gamma_i in [-45, 45] deg x delta_i in "
        "[-60, 60] deg (v = -1.39 m/s, L_d = 10 m)\n");
    std::printf("%-18s %-9s %6s %9s %9s %9s %18s  %s\n", "sweep", "plant", "runs", "converged",
                "fraction", "jackknife", "|gamma_i| < 45deg", "thesis");
    for (const auto& s : sweeps) {
      const bool fwd = s.id.rfind("forward", 0) == 0;
      const double frac = s.runs ? static_cast<double>(s.converged) / s.runs : 0.0;
      if (fwd && s.plant == PlantKind::Kinematic && s.converged != s.runs) all_met = false;
      char interior[48] = "-";
      if (!fwd && s.interior_runs > 0) {
        std::snprintf(interior, sizeof interior, "%zu/%zu %.1f%%", s.interior_converged,
                      s.interior_runs, 100.0 * s.interior_converged / s.interior_runs);
      }
      std::printf("%-18s %-9s %6zu %9zu %8.1f%% %9zu %18s  %s\n", s.id.c_str(), plant_name(s.plant),
                  s.runs, s.converged, 100.0 * frac, s.jackknife, interior,
                  fwd ? "100 % (whole state space)" : "\"a large fraction\" (Fig. 5.8)");
      out["sweeps"].push_back({{"id", s.id},
                               {"plant", plant_name(s.plant)},
                               {"runs", s.runs},
                               {"converged", s.converged},
                               {"jackknife", s.jackknife},
                               {"fraction", frac}});
      if (!fwd) {
        out["sweeps"].back()["interior_runs"] = s.interior_runs;
        out["sweeps"].back()["interior_converged"] = s.interior_converged;
      }
    }
    std::fflush(stdout);
  }

  // Robustness.
  std::vector<std::pair<RobustnessConfig, std::vector<RobustnessRow>>> studies;
  if (only.empty() || only == "robustness") {
    std::printf(
        "\nRobustness (Fig. 5.12/5.13): straight reverse, Table 5.1 truck, v = -1.39 m/s, "
        "L_d = 8 m, aligned start e_lat0 beside the line; IAE_lat [m s] of the adaptive Q (5.15) "
        "against every constant Q in [0.1, 12]; a run that jackknifes or does not converge is "
        "unstable\n");
    for (const RobustnessConfig& cfg : robustness_configs()) {
      const auto rows = robustness_study(cfg, quick ? 0.5 : 0.1);
      std::printf("%s, %s plant: %s\n", cfg.id.c_str(), plant_name(cfg.plant), cfg.text.c_str());
      std::printf("  %6s %12s %10s %12s %16s\n", "e_lat0", "adaptive IAE", "best Q", "best Q IAE",
                  "stable Q range");
      for (const auto& r : rows) {
        double best = INFINITY, best_q = NAN, qmin = NAN, qmax = NAN;
        for (std::size_t i = 0; i < r.qs.size(); ++i) {
          if (!r.q_converged[i]) continue;
          if (std::isnan(qmin)) qmin = r.qs[i];
          qmax = r.qs[i];
          if (r.q_iae[i] < best) {
            best = r.q_iae[i];
            best_q = r.qs[i];
          }
        }
        std::printf("  %6.1f %12s %10s %12s %7s..%-7s\n", r.e0,
                    r.adaptive_converged ? fmt(r.adaptive_iae, 2).c_str() : "unstable",
                    fmt(best_q, 1).c_str(), fmt(best, 2).c_str(), fmt(qmin, 1).c_str(),
                    fmt(qmax, 1).c_str());
        nlohmann::json qs = nlohmann::json::array();
        for (std::size_t i = 0; i < r.qs.size(); ++i) {
          qs.push_back(
              {{"q", r.qs[i]}, {"converged", r.q_converged[i] != 0}, {"iae_lat", r.q_iae[i]}});
        }
        out["robustness"].push_back(
            {{"config", cfg.id},
             {"plant", plant_name(cfg.plant)},
             {"e_lat0_m", r.e0},
             {"adaptive_converged", r.adaptive_converged},
             {"adaptive_iae_lat", r.adaptive_iae},
             {"best_constant_q",
              std::isnan(best_q) ? nlohmann::json(nullptr) : nlohmann::json(best_q)},
             {"best_constant_iae_lat",
              std::isfinite(best) ? nlohmann::json(best) : nlohmann::json(nullptr)},
             {"constant", qs}});
      }
      // A single constant Q matches the adaptive one when it converges for every e_lat0 and its
      // IAE is no worse than the adaptive IAE on every e_lat0.
      const std::size_t nq = rows.front().qs.size();
      std::vector<double> matching;
      double best_single_q = NAN, best_single_worst = INFINITY;
      for (std::size_t i = 0; i < nq; ++i) {
        bool all_stable = true, all_better = true;
        double worst_ratio = 0.0;
        for (const auto& r : rows) {
          if (!r.q_converged[i]) all_stable = false;
          if (!r.q_converged[i] || (r.adaptive_converged && r.q_iae[i] > r.adaptive_iae)) {
            all_better = false;
          }
          worst_ratio = std::max(worst_ratio, r.q_iae[i] / r.adaptive_iae);
        }
        if (all_better) matching.push_back(rows.front().qs[i]);
        if (all_stable && worst_ratio < best_single_worst) {
          best_single_worst = worst_ratio;
          best_single_q = rows.front().qs[i];
        }
      }
      const bool adaptive_all =
          std::all_of(rows.begin(), rows.end(), [](const auto& r) { return r.adaptive_converged; });
      std::printf(
          "  best single constant Q stable for all e_lat0: %s (worst IAE ratio to adaptive %s); "
          "constant Q matching adaptive on every e_lat0: %s; thesis claim %s\n",
          fmt(best_single_q, 1).c_str(), fmt(best_single_worst, 3).c_str(),
          matching.empty() ? "none" : std::to_string(matching.size()).c_str(),
          adaptive_all && matching.empty() ? "reproduced" : "NOT reproduced");
      out["robustness_summary"].push_back(
          {{"config", cfg.id},
           {"plant", plant_name(cfg.plant)},
           {"description", cfg.text},
           {"best_single_q",
            std::isnan(best_single_q) ? nlohmann::json(nullptr) : nlohmann::json(best_single_q)},
           {"best_single_worst_iae_ratio", std::isfinite(best_single_worst)
                                               ? nlohmann::json(best_single_worst)
                                               : nlohmann::json(nullptr)},
           {"constant_q_matching_adaptive", matching},
           {"claim_reproduced", adaptive_all && matching.empty()}});
      studies.emplace_back(cfg, rows);
      std::fflush(stdout);
    }
  }

  // Open-loop bounds of the figure-eight reverse starts.
  if (only.empty() || only == "bounds") {
    std::vector<const CaseSpec*> bound_cases;
    for (const CaseSpec& c : cases) {
      // The _b start (the row the thesis target is not met on) in every reading but _away.
      if (c.id.rfind("figure8_reverse_b", 0) == 0 && c.id.find("_away") == std::string::npos) {
        bound_cases.push_back(&c);
      }
    }
    OpenLoopBoundSetup base;
    base.restarts = quick ? 1 : 3;
    base.iterations = quick ? 2000 : 30000;
    std::vector<double> cascade_t(bound_cases.size());
    std::vector<OpenLoopBoundResult> bounds(bound_cases.size());
    std::vector<OpenLoopBoundSetup> setups(bound_cases.size(), base);
    parallel_for(bound_cases.size(), [&](std::size_t i) {
      const CaseSpec& c = *bound_cases[i];
      const SimulationResult r = run_case(c, PlantKind::Kinematic, true);
      cascade_t[i] = r.metrics.converged ? r.metrics.t_converge : -1.0;
      // Horizon: 3 s past the cascade's t_conv (at least 10 s). Open loop, the reverse hitch is
      // unstable, so a longer horizon asks the search to balance the equilibrium by dead
      // reckoning and makes it worse, not better.
      OpenLoopBoundSetup& setup = setups[i];
      setup.horizon = cascade_t[i] > 0.0 ? std::max(10.0, std::ceil(cascade_t[i]) + 3.0) : 24.0;
      // The cascade's steering at every segment boundary seeds the search.
      std::vector<double> seed;
      for (double t = 0.0; t <= setup.horizon + 1e-9; t += setup.segment) {
        const auto it =
            std::lower_bound(r.trajectory.begin(), r.trajectory.end(), t - 1e-9,
                             [](const TrajectoryPoint& p, double tt) { return p.t < tt; });
        seed.push_back(it == r.trajectory.end() ? r.trajectory.back().steering : it->steering);
      }
      bounds[i] = open_loop_convergence_bound(c.vehicle, *c.path, c.start, seed, setup);
    });
    std::printf(
        "\nOpen-loop bound (figure eight, reverse, kinematic model (3.1)): the earliest t_conv "
        "found for ANY steering within +-alpha_max and the 34.37 deg/s rate limit and the 45 deg "
        "hitch bound, ending on the path at its equilibrium at the horizon (local search seeded "
        "with the cascade's steering, %d x %d candidates; an upper bound of the optimum)\n",
        base.restarts, base.iterations);
    std::printf("%-26s %14s %9s %14s %18s  %s\n", "case", "cascade t_conv", "horizon",
                "seed (judged)", "open-loop t_conv", "thesis");
    for (std::size_t i = 0; i < bound_cases.size(); ++i) {
      const CaseSpec& c = *bound_cases[i];
      const std::string thesis = "8.2 s";
      std::printf("%-26s %14s %9s %14s %18s  %s\n", c.id.c_str(), fmt(cascade_t[i], 1).c_str(),
                  fmt(setups[i].horizon, 0).c_str(), fmt(bounds[i].seed_t_converge, 2).c_str(),
                  fmt(bounds[i].t_converge, 2).c_str(), thesis.c_str());
      out["bounds"].push_back(
          {{"id", c.id},
           {"cascade_t_converge_s",
            cascade_t[i] >= 0.0 ? nlohmann::json(cascade_t[i]) : nlohmann::json(nullptr)},
           {"horizon_s", setups[i].horizon},
           {"seed_t_converge_s", bounds[i].seed_t_converge >= 0.0
                                     ? nlohmann::json(bounds[i].seed_t_converge)
                                     : nlohmann::json(nullptr)},
           {"open_loop_t_converge_s", bounds[i].t_converge >= 0.0
                                          ? nlohmann::json(bounds[i].t_converge)
                                          : nlohmann::json(nullptr)}});
    }
    std::fflush(stdout);
  }

  std::printf("\nkinematic targets: %s\n", all_met ? "all met" : "NOT all met");
  out["kinematic_targets_met"] = all_met;

  if (svg_path) {
    std::vector<const SweepResult*> rev;
    for (const auto& s : sweeps) {
      if (s.id.rfind("reverse", 0) == 0 && s.plant == PlantKind::Kinematic) rev.push_back(&s);
    }
    if (!write_file(*svg_path, roa_svg(rev))) {
      std::fprintf(stderr, "dockpilot bench control: --svg: cannot write '%s'\n",
                   svg_path->c_str());
      return 1;
    }
  }
  if (rob_svg_path && !write_file(*rob_svg_path, robustness_svg(studies))) {
    std::fprintf(stderr, "dockpilot bench control: --robustness-svg: cannot write '%s'\n",
                 rob_svg_path->c_str());
    return 1;
  }
  if (json_path && !write_file(*json_path, out.dump(2) + "\n")) {
    std::fprintf(stderr, "dockpilot bench control: --json: cannot write '%s'\n",
                 json_path->c_str());
    return 1;
  }
  return 0;
}

}  // namespace dockpilot::cli
