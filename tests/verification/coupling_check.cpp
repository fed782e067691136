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
//  - packed_bed with -coupling_interpolation kernel (tests/cases/coupling.cmake,
//    packed_bed_end_cells): the grains' pressure-gradient force -V_p grad p summed over the
//    grains of the bed's two end cells (packed, beside clear liquid), and over the whole bed,
//    per unit solid volume, is Ergun's gradient above within 1e-3 (observed +2.6e-4 and
//    +1.3e-4 at U = 3 mm/s, +1.6e-4 and +0.8e-4 at 30 mm/s: the viscous stress of the
//    interstitial velocity's step, part of the liquid's pressure there). Before the cell gradient
//    kept each cell's drag (include/talus/coupling/interpolation.hpp) it was the central
//    difference of the cell pressures: the end cells read 0.750 of Ergun's, the whole bed 0.958
//    (10 + 2 x 3/4 of 12 layers), at every U;
//  - fluidised_bed (cases/verification/fluidised-bed): runs at 0.3 and 0.6 times the Wen & Yu
//    minimum fluidisation velocity are fixed beds (porosity 0.383 inside); the pressure gradient
//    measured inside the bed, between the centres of cell layers 3 and 7, matches Ergun's
//    above at the bed's own porosity (from the run's CSV) within 5 % (observed -2.5 % and
//    -2.1 %; -1.0 to -3.9 % over pours of 1000-1200 spheres, +0.2 % in a bed twice as tall:
//    the random packing's scatter from pour to pour). That gradient over the bed's
//    submerged weight per volume (1 - eps) (rho_p - rho_f) g, fitted (least squares) by
//    Ergun's form a (U + c U^2) with Ergun's ratio c = 1.75 rho_f d / (150 (1 - eps) mu) at the
//    bed's porosity (a free quadratic through two runs would amplify the packing noise), reaches
//    1 at the measured u_mf, within 15 % of
//    Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7, Ar = rho_f (rho_p - rho_f) g d^3
//    / mu^2 (observed +0.1 %; a correlation fitted to scattered data sets this bound, not the
//    solver), and within 5 % of Ergun's u_mf at the bed's porosity, where Ergun's gradient
//    equals the submerged weight per volume (observed +2.3 %: the gradient's -2.5 %).
//    The whole-bed drop (plenum to above the bed) intersected with the submerged weight per
//    area W / A gives u_mf within 15 % too (observed +1.7 %). It was +15.4 % (bound 20 %) while
//    the faces between a packed and a clear cell took the mean of the two cells' S, K and eps
//    and cells the mean of their faces' velocity: the bed's two ends then lost 5.3 Pa of
//    36.8 Pa at U = 2.4 mm/s (drop 0.856 of the in-bed gradient times the packing's height,
//    the solid volume over the in-bed solid fraction); with the exchange per unit fluid volume
//    of the half cells (include/talus/flow/pressure.hpp, FaceCoefficients;
//    tests/mpi/flow_porous_test.cpp, PorousStepDropIsTheBedsDrag) 0.944 (2.15 Pa missing: the
//    distributor's looser layer, eps 0.40 against 0.377, and the partly filled top cell);
//    the bed twice as tall (cases/verification/fluidised-bed/tall.opts, 14.5 cell layers
//    against 7.3) passes the same checks: in-bed gradient +0.4 % and +0.7 % from Ergun, u_mf
//    -6.5 % from Wen & Yu and +0.1 % from Ergun's at its porosity 0.377, from the whole-bed
//    drop -4.6 % (drop over gradient times height 1.02 and 0.97; 0.95 and 0.92 before);
//    the standard bed: in-bed gradient -1.7 % and -0.3 % from Ergun, u_mf -3.5 % from Wen &
//    Yu and +1.7 % from Ergun's at its porosity 0.379 (the pour's packing scatter moves these
//    by a few %: -2.5 %, +0.1 % and +2.3 % before the face change, porosity 0.383);
//    at 1.5 times it the bed is fluidised, its pressure drop W / A within 10 % (observed 1.006;
//    the in-bed gradient 0.993 of the weight per volume; 0.965 and 1.024 before);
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

// Ergun (1952): the pressure gradient through a fixed bed of porosity eps at superficial
// velocity U.
double ergun_gradient(double eps, double d, double mu, double rho, double U) {
  return 150 * (1 - eps) * (1 - eps) * mu * U / (eps * eps * eps * d * d) +
         1.75 * (1 - eps) * rho * U * U / (eps * eps * eps * d);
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
  const double ergun = ergun_gradient(eps, d, 1e-3, 1000, U);  // the case's water
  const double measured = r.at("pressure_gradient")[0];
  EXPECT_NEAR(measured, ergun, 0.05 * ergun);
  std::printf("U %.3g m/s (Re_p %.3g): dp/dz %.6g Pa/m, Ergun %.6g Pa/m, error %.2e\n", U,
              r.at("reynolds")[0], measured, ergun, measured / ergun - 1);
}

TEST(CouplingCheck, GrainsInPackedBedFeelErgunsGradient) {
  const auto r = read_csv(case_output_dir() + "/packed_bed.csv");
  const double U = r.at("superficial_velocity")[0], eps = r.at("porosity")[0],
               d = r.at("diameter")[0];
  const double ergun = ergun_gradient(eps, d, 1e-3, 1000, U);  // the case's water
  for (const char *column : {"end_grains_gradient", "grains_gradient"}) {
    const double measured = r.at(column)[0];
    EXPECT_NEAR(measured, ergun, 1e-3 * ergun) << column;
    std::printf("U %.3g m/s: %s %.6g Pa/m, Ergun %.6g Pa/m, error %.2e\n", U, column, measured,
                ergun, measured / ergun - 1);
  }
}

// The fluidised-bed runs `name`_U<velocity> are siblings of this check's case output
// (tests/cases/coupling.cmake).
std::map<std::string, std::vector<double>> fluidised_run(const std::string &name,
                                                         const std::string &velocity) {
  const std::string dir = case_output_dir();
  return read_csv(dir.substr(0, dir.find_last_of('/')) + "/" + name + "_U" + velocity +
                  "/fluidised_bed.csv");
}

// A bed's two fixed-bed runs, at 0.3 and 0.6 times the Wen & Yu u_mf.
struct FixedBeds {
  explicit FixedBeds(const std::string &name)
      : a(fluidised_run(name, "2.4e-3")), b(fluidised_run(name, "4.8e-3")) {}
  std::map<std::string, std::vector<double>> a, b;
  double d = a.at("diameter")[0], rho_p = a.at("density")[0], rho_f = a.at("fluid_density")[0],
         mu = a.at("viscosity")[0], g = 9.81;
  double ar = rho_f * (rho_p - rho_f) * g * d * d * d / (mu * mu);
  // The two beds' own porosity, where the in-bed gradient is measured.
  double eps = 0.5 * (a.at("bed_porosity")[0] + b.at("bed_porosity")[0]);
};

// u_mf where the fixed bed's measured drag, fitted (least squares through the origin) by Ergun's
// form k (U + c U^2) with Ergun's ratio c = 1.75 rho_f d / (150 (1 - eps) mu) at the bed's
// porosity (a free quadratic through two runs would amplify the packing noise), carries the
// bed: `carried` names the CSV column of measured drag over weight.
double fitted_minimum_fluidisation(const FixedBeds &r, const std::string &carried) {
  const double c = 1.75 * r.rho_f * r.d / (150 * (1 - r.eps) * r.mu);
  double xy = 0, xx = 0;
  for (const auto *run : {&r.a, &r.b}) {
    const double u = run->at("superficial_velocity")[0], x = u + c * u * u;
    xy += x * run->at(carried)[0];
    xx += x * x;
  }
  const double k = xy / xx;
  return (-1 + std::sqrt(1 + 4 * c / k)) / (2 * c);
}

// The minimum fluidisation velocity of a bed, measured and from the references (m/s).
struct MinimumFluidisation {
  double in_bed, whole_bed, wen_yu, ergun;
};

MinimumFluidisation minimum_fluidisation(const FixedBeds &r) {
  const double wen_yu = r.mu * (std::sqrt(33.7 * 33.7 + 0.0408 * r.ar) - 33.7) / (r.rho_f * r.d);
  // Ergun's gradient at the bed's porosity equal to its submerged weight per volume,
  // (1 - eps) (rho_p - rho_f) g: 1.75 Re^2 + 150 (1 - eps) Re = eps^3 Ar.
  const double b = 150 * (1 - r.eps) / 1.75,
               ergun = r.mu * (-b + std::sqrt(b * b + 4 * r.eps * r.eps * r.eps * r.ar / 1.75)) /
                       (2 * r.rho_f * r.d);
  const MinimumFluidisation m{fitted_minimum_fluidisation(r, "bed_ratio"),
                              fitted_minimum_fluidisation(r, "ratio"), wen_yu, ergun};
  EXPECT_LT(r.a.at("ratio")[0], 0.9);  // both still fixed beds
  EXPECT_LT(r.b.at("ratio")[0], 0.9);
  std::printf("u_mf in the bed %.4g m/s, from the whole-bed drop %.4g m/s; Ergun at the bed's "
              "porosity %.4f: %.4g m/s, Wen & Yu %.4g m/s (Ar %.4g): errors %.2e against Wen & "
              "Yu, %.2e against Ergun, whole bed %.2e against Wen & Yu\n",
              m.in_bed, m.whole_bed, r.eps, ergun, wen_yu, r.ar, m.in_bed / wen_yu - 1,
              m.in_bed / ergun - 1, m.whole_bed / wen_yu - 1);
  return m;
}

// The in-bed gradient of both fixed beds against Ergun at each bed's own porosity, within 5 %.
void expect_ergun_at_own_porosity(const FixedBeds &r) {
  for (const auto *run : {&r.a, &r.b}) {
    const double U = run->at("superficial_velocity")[0], eps = run->at("bed_porosity")[0];
    const double ergun = ergun_gradient(eps, r.d, r.mu, r.rho_f, U);
    const double measured = run->at("bed_pressure_gradient")[0];
    EXPECT_NEAR(measured, ergun, 0.05 * ergun);
    std::printf("U %.3g m/s: bed porosity %.4f, in-bed dp/dz %.6g Pa/m, Ergun %.6g Pa/m, error "
                "%.2e\n",
                U, eps, measured, ergun, measured / ergun - 1);
  }
}

TEST(CouplingCheck, FluidisedBedGradientMatchesErgunAtItsOwnPorosity) {
  expect_ergun_at_own_porosity(FixedBeds("fluidised_bed"));
}

TEST(CouplingCheck, FluidisedBedMinimumFluidisationVelocityMatchesWenYu) {
  const auto m = minimum_fluidisation(FixedBeds("fluidised_bed"));
  EXPECT_NEAR(m.in_bed, m.wen_yu, 0.15 * m.wen_yu);
  EXPECT_NEAR(m.in_bed, m.ergun, 0.05 * m.ergun);
  EXPECT_NEAR(m.whole_bed, m.wen_yu, 0.15 * m.wen_yu);
  const auto fluidised = fluidised_run("fluidised_bed", "12e-3");
  EXPECT_NEAR(fluidised.at("ratio")[0], 1.0, 0.10);  // the liquid carries the bed
  std::printf("at U = %.3g m/s pressure drop / weight %.3f (in the bed %.3f)\n",
              fluidised.at("superficial_velocity")[0], fluidised.at("ratio")[0],
              fluidised.at("bed_ratio")[0]);
}

TEST(CouplingCheck, TallFluidisedBedWholeBedMinimumFluidisationVelocityMatchesWenYu) {
  const FixedBeds tall("fluidised_bed_tall");
  expect_ergun_at_own_porosity(tall);
  const auto m = minimum_fluidisation(tall);
  EXPECT_NEAR(m.in_bed, m.wen_yu, 0.15 * m.wen_yu);
  EXPECT_NEAR(m.in_bed, m.ergun, 0.05 * m.ergun);
  EXPECT_NEAR(m.whole_bed, m.wen_yu, 0.15 * m.wen_yu);
}

}  // namespace
