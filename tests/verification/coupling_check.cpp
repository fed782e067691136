// Checks of the coupled CFD-DEM verification cases (tests/cases/coupling.cmake), each against an
// independent reference written here:
//  - settling (cases/verification/settling): one sphere released at rest in a quiescent liquid,
//    two-way coupled, ends at the Schiller-Naumann terminal velocity
//        (rho_p - rho_f) g pi d^3/6 = 1/2 C_D rho_f pi d^2/4 u_t^2,  C_D = 24/Re (1 + 0.15 Re^0.687)
//    within 2 % (observed: 5e-6 at Re 0.17, 1.4e-4 at Re 37; the remainder is the velocity the
//    sphere induces in its own cell, which shrinks with d / h);
//  - packed_bed (cases/verification/packed-bed): the pressure gradient inside a fixed bed of
//    porosity eps against Ergun (1952),
//        dp/L = 150 (1-eps)^2 mu U / (eps^3 d^2) + 1.75 (1-eps) rho_f U^2 / (eps^3 d),
//    within 5 %, recomputed here from the case's U, eps, d (observed 1e-12 for Re_p 1-30: the
//    Gidaspow drag of a uniform bed is Ergun's law, and the discrete VANS balance keeps it);
//  - every coupled case: the momentum the fluid receives in a step, sum_c S_c V_c dt, is minus
//    the drag impulse the particles received, to round-off: 1e-11 relative, the rounding of sums
//    over 10^3-10^4 spheres and cells (observed 3e-16 for one sphere, 2e-12 for 1536).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"

namespace {

using talus::test::case_output_dir;
using talus::test::read_csv;

double schiller_naumann_terminal(double rho_p, double rho_f, double mu, double d, double g) {
  // Solve C_D(Re) Re^2 = 4/3 Ar by bisection on Re (monotone).
  const double ar = rho_f * (rho_p - rho_f) * g * d * d * d / (mu * mu);
  auto f = [&](double re) { return 24 * re * (1 + 0.15 * std::pow(re, 0.687)) - 4.0 / 3.0 * ar; };
  double lo = 0, hi = 1000;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi) * mu / (rho_f * d);
}

TEST(CouplingCheck, MomentumBalanceToRoundOff) {
  const auto series = read_csv(case_output_dir() + "/time_series.csv");
  const auto &balance = series.at("balance");
  ASSERT_FALSE(balance.empty());
  const double worst = *std::max_element(balance.begin(), balance.end());
  EXPECT_LT(worst, 1e-11);
  std::printf("momentum balance over %zu steps: largest relative mismatch %.2e\n",
              balance.size(), worst);
}

TEST(CouplingCheck, SettlingReachesSchillerNaumannTerminalVelocity) {
  const auto r = read_csv(case_output_dir() + "/settling.csv");
  const double reference =
      schiller_naumann_terminal(r.at("density")[0], r.at("fluid_density")[0],
                                r.at("viscosity")[0], r.at("diameter")[0], 9.81);
  const double speed = r.at("speed")[0];
  EXPECT_NEAR(speed, reference, 0.02 * reference);
  std::printf("terminal speed %.6g m/s, Schiller-Naumann %.6g m/s (Re %.3g): error %.2e\n", speed,
              reference, r.at("reynolds")[0], speed / reference - 1);
}

TEST(CouplingCheck, PackedBedPressureGradientMatchesErgun) {
  const auto r = read_csv(case_output_dir() + "/packed_bed.csv");
  const double U = r.at("superficial_velocity")[0], eps = r.at("porosity")[0],
               d = r.at("diameter")[0];
  const double mu = 1e-3, rho = 1000;  // the case's water
  const double ergun = 150 * (1 - eps) * (1 - eps) * mu * U / (eps * eps * eps * d * d) +
                       1.75 * (1 - eps) * rho * U * U / (eps * eps * eps * d);
  const double measured = r.at("pressure_gradient")[0];
  EXPECT_NEAR(measured, ergun, 0.05 * ergun);
  std::printf("U %.3g m/s (Re_p %.3g): dp/dz %.6g Pa/m, Ergun %.6g Pa/m, error %.2e\n", U,
              r.at("reynolds")[0], measured, ergun, measured / ergun - 1);
}

}  // namespace
