#include "dockpilot/control/HitchLinearization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "dockpilot/model/KinematicModel.hpp"

namespace dockpilot {
namespace {

// Vehicles with both hitch signs: Table 5.1 (H > 0) and the Astolfi set-up (H < 0).
std::vector<VehicleParams> vehicles() {
  VehicleParams a;
  VehicleParams b;
  b.L1 = 5.0;
  b.L2 = 5.0;
  b.H = -2.5;
  return {a, b};
}

TEST(HitchLinearization, ABarAndBBarMatchNumericJacobianOfTheModel) {
  for (const VehicleParams& p : vehicles()) {
    const KinematicModel m(p);
    const HitchLinearization lin(p);
    for (const double g : {-0.6, -0.2, 0.0, 0.3, 0.7}) {
      for (const double a : {-0.5, -0.1, 0.0, 0.25, 0.6}) {
        for (const double v : {-1.39, 2.0}) {
          const double h = 1e-6;
          const double dg = (m.gamma_rate(g + h, v, a) - m.gamma_rate(g - h, v, a)) / (2 * h);
          const double da = (m.gamma_rate(g, v, a + h) - m.gamma_rate(g, v, a - h)) / (2 * h);
          EXPECT_NEAR(v * lin.a_bar(g, a), dg, 1e-7) << "H " << p.H << " g " << g << " a " << a;
          EXPECT_NEAR(v * lin.b_bar(g, a), da, 1e-7) << "H " << p.H << " g " << g << " a " << a;
        }
      }
    }
  }
}

TEST(HitchLinearization, EquilibriumSteeringHoldsTheHitchAngle) {
  for (const VehicleParams& p : vehicles()) {
    const KinematicModel m(p);
    const HitchLinearization lin(p);
    for (const double g : {-0.7, -0.3, 0.1, 0.5}) {
      EXPECT_NEAR(m.gamma_rate(g, -1.0, lin.steering_for_hitch(g)), 0.0, 1e-12);
    }
  }
}

// Corrected (5.7): driving the steady steering of gamma_e, the trailer axle runs a circle of
// curvature kappa_t; checked by simulating the model and measuring the trailer heading change
// per metre of trailer-axle travel.
TEST(HitchLinearization, TrailerCurvatureOfTheEquilibriumMatchesTheModel) {
  for (const VehicleParams& p : vehicles()) {
    const KinematicModel m(p);
    const HitchLinearization lin(p);
    for (const double kappa : {-0.08, -0.02, 0.03, 0.07}) {
      const double g = lin.hitch_for_trailer_curvature(kappa);
      EXPECT_NEAR(lin.trailer_curvature_for_hitch(g), kappa, 1e-12);
      const double a = lin.steering_for_hitch(g);
      for (const double v : {-1.0, 1.0}) {
        TruckAxleState s{g, 0.0, 0.0, 0.0};
        TrailerAxleState t0 = to_trailer_axle(s, p);
        double travelled = 0.0;
        for (int i = 0; i < 1000; ++i) {
          const TruckAxleState n = m.step(s, v, a, 0.01);
          const TrailerAxleState a0 = to_trailer_axle(s, p), a1 = to_trailer_axle(n, p);
          // Signed along the trailer's own +x axis.
          travelled += (a1.x - a0.x) * std::cos(a0.delta) + (a1.y - a0.y) * std::sin(a0.delta);
          s = n;
        }
        const TrailerAxleState t1 = to_trailer_axle(s, p);
        EXPECT_NEAR(hitch_angle(s.beta, s.delta), g, 1e-9);
        EXPECT_NEAR((t1.delta - t0.delta) / travelled, kappa, 1e-6) << "H " << p.H << " v " << v;
      }
    }
  }
}

TEST(HitchLinearization, LqGainSolvesTheScalarRiccatiEquationAndStabilises) {
  for (const VehicleParams& p : vehicles()) {
    const HitchLinearization lin(p);
    for (const double g : {-0.5, 0.0, 0.4}) {
      const double ae = lin.steering_for_hitch(g);
      const double A = lin.a_bar(g, ae), B = lin.b_bar(g, ae);
      for (const double q : {0.1, 1.0, 11.0}) {
        for (const double v : {-1.39, 1.0}) {
          const double L = HitchLinearization::lq_gain(A, B, q, v);
          const double a = v * A, b = v * B;
          const double P = L / b;  // u = -b P x = -L x
          EXPECT_NEAR(2 * a * P - b * b * P * P + q, 0.0, 1e-9);
          EXPECT_GT(P, 0.0);
          EXPECT_LT(a - b * L, 0.0);  // closed-loop pole in the left half plane
        }
      }
      // Slip 4 form for reverse.
      EXPECT_NEAR(HitchLinearization::lq_gain(A, B, 11.0, -1.0),
                  (A - std::sqrt(A * A + B * B * 11.0)) / B, 1e-12);
    }
  }
  EXPECT_THROW(HitchLinearization::lq_gain(-0.1, 0.0, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(HitchLinearization::lq_gain(-0.1, 0.3, -1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(HitchLinearization::lq_gain(-0.1, 0.3, 1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot
