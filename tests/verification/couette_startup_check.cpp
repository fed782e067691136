// Checks of start-up plane Couette flow through the coupled solver's fluid part
// (tests/cases/couette_startup.cmake; scene couette_startup): the lid y = h impulsively started
// at U, nu t / h^2 = 0.05, against the series solution
//   u = U (1 - s/h) - (2U/pi) sum_n (1/n) sin(n pi s/h) exp(-n^2 pi^2 nu t / h^2),  s = h - y
// (evaluated by the scene, 400 terms):
//  - space: the RMS error over the cell centres at 8, 16, 32 cells across (dt = 2e-5, time
//    error ~1e-10) falls with an observed order between 1.7 and 2.3, second order expected
//    (observed 1.83 and 1.88: 1.85e-3, 5.20e-4, 1.41e-4 of U; the impulsive start's corner
//    singularity and the wall ghost keep it slightly below 2 at these sizes); at 32 cells below
//    2e-4 of U;
//  - time: at 16 cells the RMS difference between runs at dt = 4e-4, 2e-4, 1e-4 (below the
//    explicit viscous limit 7.3e-4) falls with an observed order between 1.8 and 2.2: the
//    Adams-Bashforth 2 projection is second order (observed 2.008);
//  - fluid fraction: with a uniform fixed eps = 0.5 (the run's phi_max is 0.5: the fraction is
//    there) every profile equals the eps = 1 one to 1e-9 of U (observed: bit for bit, eps
//    cancels exactly from predictor and projection when K = 0), as the volume-averaged
//    equations reduce to the same diffusion equation (see src/scene/couette_startup.cpp), so
//    the orders above hold for it too.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

using talus::test::case_output_dir;
using talus::test::read_csv;

std::vector<double> profile(const std::string &run) {
  return read_csv(case_output_dir() + "/couette_startup_" + run + "/couette_startup.csv").at("u");
}

double rms_error(const std::string &run) {
  const auto e = read_csv(case_output_dir() + "/couette_startup_" + run + "/couette_startup.csv")
                     .at("error");
  double sum = 0;
  for (double x : e) sum += x * x;
  return std::sqrt(sum / e.size());
}

double rms_difference(const std::vector<double> &a, const std::vector<double> &b) {
  EXPECT_EQ(a.size(), b.size());
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum / a.size());
}

TEST(CouetteStartupCheck, SecondOrderInSpace) {
  for (const std::string eps : {"1", "0.5"}) {
    const double e8 = rms_error("eps" + eps + "_n8"), e16 = rms_error("eps" + eps + "_n16"),
                 e32 = rms_error("eps" + eps + "_n32");
    const double p1 = std::log2(e8 / e16), p2 = std::log2(e16 / e32);
    std::printf("eps %s: RMS errors %.3e %.3e %.3e, observed orders %.3f %.3f\n", eps.c_str(), e8,
                e16, e32, p1, p2);
    EXPECT_GT(p1, 1.7);
    EXPECT_LT(p1, 2.3);
    EXPECT_GT(p2, 1.7);
    EXPECT_LT(p2, 2.3);
    EXPECT_LT(e32, 2e-4);
  }
}

TEST(CouetteStartupCheck, SecondOrderInTime) {
  for (const std::string eps : {"1", "0.5"}) {
    const auto u1 = profile("eps" + eps + "_dt4e-4"), u2 = profile("eps" + eps + "_dt2e-4"),
               u3 = profile("eps" + eps + "_dt1e-4");
    const double d1 = rms_difference(u1, u2), d2 = rms_difference(u2, u3);
    const double p = std::log2(d1 / d2);
    std::printf("eps %s: step-halving differences %.3e %.3e, observed order %.3f\n", eps.c_str(),
                d1, d2, p);
    EXPECT_GT(d2, 0.0);
    EXPECT_GT(p, 1.8);
    EXPECT_LT(p, 2.2);
  }
}

TEST(CouetteStartupCheck, UniformFluidFractionGivesThePlainFlow) {
  for (const std::string run : {"n8", "n16", "n32", "dt4e-4", "dt2e-4", "dt1e-4"}) {
    EXPECT_LT(rms_difference(profile("eps1_" + run), profile("eps0.5_" + run)), 1e-9) << run;
    const auto last =
        talus::test::read_last_series(case_output_dir() + "/couette_startup_eps0.5_" + run);
    EXPECT_NEAR(last.at("phi_max").back(), 0.5, 1e-12) << run;
  }
}

}  // namespace
