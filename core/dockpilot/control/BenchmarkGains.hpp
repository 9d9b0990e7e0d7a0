#pragma once

#include "dockpilot/control/ForwardPurePursuit.hpp"
#include "dockpilot/control/ReversePurePursuitLq.hpp"

/// Named gain presets of the path-following benchmarks of Table 6.8 (thesis section 6.2), shared
/// by `dockpilot bench control` and the tests that pin its figures. Units as in the parameter
/// structs: k_L, k_p [1/m]; k_gamma [m]; k_v [s]; k_e, Q_l, Q_u, k_s [-]; look-ahead bounds
/// L_l, L_u [m]. Table 6.8 lists L_u < L_l in three rows: the bounds are swapped (parameters.md,
/// slip 5) and are given here un-swapped (L_l the lower bound). The `*_table68()` presets are the
/// table as printed; the others are what the benchmark runs, with each deviation named and
/// justified (docs/control-benchmark.md).
namespace dockpilot::benchmark_gains {

/// Table 6.8, straight path in reverse (Pradalier rig L1 = L2 = 1.2 m, H = -0.45 m).
inline ReversePurePursuitLqParams straight_reverse() {
  ReversePurePursuitLqParams g;
  g.k_L = 3.5;
  g.k_p = 0.48;
  g.k_gamma = 0.52;
  g.k_v = 0.22;
  g.k_e = 2.98;
  g.L_l = 2.8;
  g.L_u = 6.0;
  g.Q_l = 2.0;
  g.Q_u = 10.5;
  return g;
}

/// Table 6.8, circular path in reverse (Astolfi rig L1 = L2 = 5 m, H = -2.5 m), as printed.
inline ReversePurePursuitLqParams circle_reverse_table68() {
  ReversePurePursuitLqParams g;
  g.k_L = 1.20;
  g.k_p = 0.60;
  g.k_gamma = 0.30;
  g.k_v = 0.22;
  g.k_e = 2.98;
  g.L_l = 2.8;
  g.L_u = 6.0;
  g.Q_l = 0.5;
  g.Q_u = 3.6;
  return g;
}

/// The benchmark's circle_reverse gains: Table 6.8 with L_u = 10 m (turns round faster: t_conv
/// 97.9 s -> 76.6 s with the centred turn-round) and the reference hitch allowed up to 0.95
/// gamma_max for the tightest turn-round (MO_lat 9.88 m at 0.9, 9.26 m at 0.95).
inline ReversePurePursuitLqParams circle_reverse() {
  ReversePurePursuitLqParams g = circle_reverse_table68();
  g.L_u = 10.0;
  g.gamma_ref_fraction = 0.95;
  return g;
}

/// Table 6.8, figure-eight path in reverse (Table 5.1 test truck), as printed.
inline ReversePurePursuitLqParams figure8_reverse_table68() {
  ReversePurePursuitLqParams g;
  g.k_L = 3.67;
  g.k_p = 2.48;
  g.k_gamma = 0.52;
  g.k_v = 0.22;
  g.k_e = 1.0;
  g.L_l = 2.8;
  g.L_u = 8.0;
  g.Q_l = 0.5;
  g.Q_u = 11.0;
  return g;
}

/// The benchmark's figure8_reverse gains. With figure8_reverse_table68() the cascade converges
/// only after the curvature switch at half lap (t_conv about 150 s: with a 3-4 m look-ahead for
/// a 9 m trailer and Q = 11 it rings about the first circle). These come from a random search
/// over all cascade gains with the hitch-rate feed-forward on (both Table 6.8 starts, objective
/// max(t_a / 11.8 s, t_b / 8.2 s)).
inline ReversePurePursuitLqParams figure8_reverse() {
  ReversePurePursuitLqParams g;
  g.k_L = 8.13;
  g.k_p = 1.66;
  g.k_gamma = 1.80;
  g.k_v = 0.22;
  g.k_e = 1.17;
  g.L_l = 3.09;
  g.L_u = 4.90;
  g.Q_l = 1.91;
  g.Q_u = 2.51;
  g.gamma_ref_fraction = 0.96;
  g.gamma_rate_feedforward = 0.94;
  g.ff_tau = 0.23;
  return g;
}

/// Table 6.8, figure-eight path in forward motion (Table 5.1 test truck), as printed (the area
/// term of (5.4) with k_s = 16; an earlier reading of its sign needed k_s = 0 here).
inline ForwardPurePursuitParams figure8_forward() {
  ForwardPurePursuitParams g;
  g.k_s = 16.0;
  g.k_v = 0.22;
  g.k_e = 1.80;
  g.L_l = 1.0;
  g.L_u = 10.0;
  return g;
}

}  // namespace dockpilot::benchmark_gains
