#include "dockpilot/planning/PortableRandom.hpp"

#include <gtest/gtest.h>

namespace dockpilot {
namespace {

TEST(PortableRandom, SameSeedSameDrawsAndSaneMoments) {
  PortableRandom a(42), b(42), c(43);
  double su = 0, suu = 0, sn = 0, snn = 0;
  const int n = 200000;
  bool differs = false;
  for (int i = 0; i < n; ++i) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    differs |= u != c.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    suu += u * u;
    const double z = a.normal();
    b.normal();
    c.normal();
    sn += z;
    snn += z * z;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(suu / n - 0.25, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(snn / n, 1.0, 0.015);
}

TEST(PortableRandom, FirstWordIsTheStandardEngine) {
  // std::mt19937_64 output is fixed by the standard: 10000th value for the default seed.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
  PortableRandom r(5489u);
  std::mt19937_64 f(5489u);
  EXPECT_EQ(r.uniform(), static_cast<double>(f() >> 11) * 0x1.0p-53);
}

}  // namespace
}  // namespace dockpilot
