// Flows the discrete scheme must reproduce exactly (up to the Poisson tolerance, relative
// 1e-9, and the 10 digits of the CSV files):
//  - Channel.ExactProfile: plane Poiseuille and Couette flow (case.poiseuille, case.couette),
//    open-channel flow (case.open_channel), developed flow after an inflow (case.channel_inflow,
//    case.channel_discharge*) from rest to steady state, largest |u - u_exact| <= 1e-9 of the
//    largest |u_exact| (measured 2e-11 or less);
//  - Channel.Hydrostatic: the pressure under an open top (case.open_channel) is the hydrostatic
//    column to 1e-9 of the pressure at the bed;
//  - TwoLayer.AtRestAndHydrostatic: water under air, 1000:1 (case.two_layer): the largest
//    speed over the run stays below 1e-8 m/s (measured 2e-11) and the pressure differences
//    match the hydrostatic column to 1e-9 of the pressure at the bottom.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test_support.hpp"

TEST(Channel, ExactProfile) {
  auto profile = talus::test::read_csv(talus::test::case_output_dir() + "/channel_profile.csv");
  const auto &u = profile["u"], &exact = profile["u_exact"];
  ASSERT_FALSE(u.empty());
  double worst = 0.0, scale = 0.0;
  for (std::size_t n = 0; n < u.size(); ++n) {
    worst = std::max(worst, std::abs(u[n] - exact[n]));
    scale = std::max(scale, std::abs(exact[n]));
  }
  std::printf("largest |u - u_exact| = %.3e of max |u_exact| = %.4g m/s (tolerance 1e-9)\n",
              worst / scale, scale);
  EXPECT_LE(worst, 1e-9 * scale);
}

namespace {
// A pressure column file (p, p_exact, bottom first) against its hydrostatic reference.
void expect_hydrostatic(const std::string &path) {
  auto column = talus::test::read_csv(path);
  ASSERT_FALSE(column["p"].empty());
  const double bottom = std::abs(column["p_exact"].front());
  double worst = 0.0;
  for (std::size_t n = 0; n < column["p"].size(); ++n)
    worst = std::max(worst, std::abs(column["p"][n] - column["p_exact"][n]));
  std::printf("largest pressure error %.3e Pa of %.4g Pa (tolerance 1e-9)\n", worst, bottom);
  EXPECT_LE(worst, 1e-9 * bottom);
}
}  // namespace

TEST(Channel, Hydrostatic) {
  expect_hydrostatic(talus::test::case_output_dir() + "/channel_pressure.csv");
}

TEST(TwoLayer, AtRestAndHydrostatic) {
  const std::string dir = talus::test::case_output_dir();
  auto series = talus::test::read_csv(dir + "/time_series.csv");
  ASSERT_FALSE(series["speed_max"].empty());
  const double speed = *std::max_element(series["speed_max"].begin(), series["speed_max"].end());
  std::printf("largest speed over %zu steps: %.3e m/s (limit 1e-8)\n", series["speed_max"].size(),
              speed);
  EXPECT_LT(speed, 1e-8);
  expect_hydrostatic(dir + "/hydrostatic.csv");
}
