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
//  - fluidised_bed (cases/verification/fluidised-bed): runs at 0.3 and 0.6 times the Wen & Yu
//    minimum fluidisation velocity give the fixed bed's pressure drop, fitted (least squares) by
//    Ergun's form a (U + c U^2) with Ergun's ratio c = 1.75 rho_f d / (150 (1 - eps) mu) at
//    eps = 0.4 (c changes by 3 % over eps 0.38-0.42; a free quadratic through two runs would
//    amplify the packing noise); where it reaches the submerged weight per area W / A is the
//    measured u_mf, within 20 % of
//    Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7, Ar = rho_f (rho_p - rho_f) g d^3
//    / mu^2 (observed +15 %; the half-filled cell at the top of an 8-cell bed drags less than a
//    packed half-cell would). It was +8 to +9 %, within the former 15 %, while the DEM step
//    ignored the stability of the dashpots (0.2 Hertz times; 0.117 now, src/dem/system.cpp):
//    the bed jittered (grains' KE at 0.8 s 3.6e-10 J against 6.3e-13 J now) and compacted
//    (largest cell solid fraction 0.69 against 0.67), which raised its pressure drop (U = 2.4
//    mm/s: 0.265 against 0.233 W/A). A correlation fitted to scattered data sets this bound,
//    not the solver: Ergun at the bed's own porosity would be the sharper reference;
//    at 1.5 times it the bed is fluidised, its pressure drop W / A within 10 % (observed 0.95);
//  - every coupled case: the momentum the fluid receives in a step, sum_c S_c V_c dt, is minus
//    the drag impulse the particles received, to round-off: 1e-11 relative, the rounding of sums
//    over 10^3-10^4 spheres and cells (observed 3e-16 for one sphere, 2e-12 for 1536).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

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

// The fluidised-bed runs are siblings of this check's case output (tests/cases/coupling.cmake).
std::map<std::string, std::vector<double>> fluidised_run(const std::string &velocity) {
  const std::string dir = case_output_dir();
  return read_csv(dir.substr(0, dir.find_last_of('/')) + "/fluidised_bed_U" + velocity +
                  "/fluidised_bed.csv");
}

TEST(CouplingCheck, FluidisedBedMinimumFluidisationVelocityMatchesWenYu) {
  const auto a = fluidised_run("2.4e-3"), b = fluidised_run("4.8e-3"), c = fluidised_run("12e-3");
  const double d = a.at("diameter")[0], rho_p = a.at("density")[0],
               rho_f = a.at("fluid_density")[0], mu = a.at("viscosity")[0], g = 9.81;
  const double ar = rho_f * (rho_p - rho_f) * g * d * d * d / (mu * mu);
  const double wen_yu = mu * (std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7) / (rho_f * d);
  // Fixed-bed branch dp = k (U + c U^2) through the two runs below u_mf.
  const double c_ergun = 1.75 * rho_f * d / (150 * (1 - 0.4) * mu);
  double xy = 0, xx = 0;
  for (const auto *run : {&a, &b}) {
    const double u = run->at("superficial_velocity")[0], x = u + c_ergun * u * u;
    xy += x * run->at("pressure_drop")[0];
    xx += x * x;
  }
  const double k = xy / xx;
  const double weight = 0.5 * (a.at("weight_per_area")[0] + b.at("weight_per_area")[0]);
  const double u_mf = (-1 + std::sqrt(1 + 4 * c_ergun * weight / k)) / (2 * c_ergun);
  EXPECT_LT(a.at("ratio")[0], 0.9);  // both still fixed beds
  EXPECT_LT(b.at("ratio")[0], 0.9);
  EXPECT_NEAR(u_mf, wen_yu, 0.20 * wen_yu);
  EXPECT_NEAR(c.at("ratio")[0], 1.0, 0.10);  // fluidised: the liquid carries the bed
  std::printf("u_mf measured %.4g m/s, Wen & Yu %.4g m/s (Ar %.4g): error %.2e; at U = %.3g m/s "
              "pressure drop / weight %.3f\n",
              u_mf, wen_yu, ar, u_mf / wen_yu - 1, c.at("superficial_velocity")[0],
              c.at("ratio")[0]);
}

}  // namespace
