// Checks of the pour cases (tests/cases/pour.cmake, scene src/scene/pour.cpp).
//  - Monodisperse spheres poured at random and settled under gravity reach a random packing:
//    bulk packing fraction 0.58-0.64 (between random loose packing of frictional spheres,
//    ~0.55-0.60, and random close packing, ~0.64; the LIGGGHTS peer finds 0.606-0.612 on the
//    same scene, ../shared/peers/README.md). Measured as in.settle does, on the core box away
//    from walls, floor and top.
//  - Clumps poured the same way all stay in the box (the scene stops the run if one is lost)
//    and come to rest: the final kinetic energy is below 1 % of the largest during the pour.
//  - A continuous feed (-dem_feed_rate) of two size classes into the box while an outlet over
//    the floor removes what reaches it: every body fed is either still there or counted in
//    transport.csv (100 poured + 500/s x 0.3 s fed, within one body), bodies of both classes
//    leave, and each class's kg/s is its count times the mass of one body of that class
//    (rho pi d^3 / 6, every shape has the volume of its volume-equivalent sphere) over the
//    interval, to the CSV's 10 digits.
//  - A bed frozen below 30 mm at t = 0.15 s (-dem_freeze_below, -dem_freeze_time) while the
//    pour goes on: in the snapshots at 0.2 and 0.3 s every frozen body sits exactly where it
//    was, at rest, with its centre below 30 mm, while the bodies still falling land on it.
//  - A heavily damped frictional bed (300 spheres of d = 10 mm, e = 0.05, mu = 0.6, poured for
//    0.2 s) comes to rest: at t = 1.6 s its rms speed sqrt(2 KE / M) (KE with the spin, an
//    upper bound) is below 1e-5 sqrt(g d) = 3.1 um/s. sqrt(g d) is the speed a grain gains
//    falling its own diameter, the scale of every motion in a bed under gravity. With passive
//    contacts the KE of a bed at rest decays exponentially (measured 1.2e-11 m/s at 1.6 s,
//    4e-6 at 1.0 s: a surface grain rolls down the heap until ~0.9 s, no rolling resistance);
//    the old Coulomb reset, which stored the dashpot's force as spring displacement
//    (include/talus/dem/contact_model.hpp), pumped energy in and held the bed at 2.9e-5 m/s
//    (9e-5 sqrt(g d)) from 1.0 s on, indefinitely: the bound sits between the two by an order
//    of magnitude on that side and five on this one. A bound of 1e-3 sqrt(g d) would not
//    tell them apart. Other seeds can leave a lone sphere rolling on the floor at constant
//    speed (no rolling resistance: physical), so the case keeps the benchmark's seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "hdf5_test_support.hpp"
#include "test_support.hpp"

namespace {

std::map<std::string, std::vector<double>> pour() {
  return talus::test::read_csv(talus::test::case_output_dir() + "/pour.csv");
}

}  // namespace

TEST(PourCheck, MonodisperseBulkPackingFraction) {
  const auto p = pour();
  EXPECT_EQ(p.at("count")[0], 2400);
  EXPECT_GT(p.at("n_core")[0], 500);  // enough spheres in the core to measure
  EXPECT_GE(p.at("phi_core")[0], 0.58);
  EXPECT_LE(p.at("phi_core")[0], 0.64);
  std::printf("phi_core = %.4f (n_core = %.0f), phi_bed = %.4f\n", p.at("phi_core")[0],
              p.at("n_core")[0], p.at("phi_bed")[0]);
}

TEST(PourCheck, ClumpsSettle) {
  const auto p = pour();
  EXPECT_EQ(p.at("count")[0], 250);
  const auto s = talus::test::read_csv(talus::test::case_output_dir() + "/time_series.csv");
  const auto &ke = s.at("kinetic_energy");
  const double peak = *std::max_element(ke.begin(), ke.end());
  EXPECT_LT(ke.back(), 0.01 * peak);
  EXPECT_EQ(s.at("bodies").back(), 250);
  std::printf("clumps: final KE / peak KE = %.3g, phi_core = %.4f\n", ke.back() / peak,
              p.at("phi_core")[0]);
}

TEST(PourCheck, DampedFrictionalBedComesToRest) {
  const auto s = talus::test::read_csv(talus::test::case_output_dir() + "/time_series.csv");
  const double d = 0.01, rho = 2650, g = 9.81, bodies = s.at("bodies").back();
  const double mass = bodies * rho * M_PI / 6 * d * d * d;
  const double rms_speed = std::sqrt(2 * s.at("kinetic_energy").back() / mass);
  const double limit = 1e-5 * std::sqrt(g * d);
  EXPECT_EQ(bodies, 300);
  EXPECT_GE(s.at("t").back(), 1.6 - 1e-9);
  EXPECT_LT(rms_speed, limit);
  std::printf("damped frictional bed: rms speed %.3g m/s at t = %.3f s (limit %.3g m/s)\n",
              rms_speed, s.at("t").back(), limit);
}

TEST(PourCheck, FeedAndOutletAccountForEveryBody) {
  const double rho = 2650, interval = 0.05, diameters[2] = {0.006, 0.01};
  const auto t = talus::test::read_csv(talus::test::case_output_dir() + "/transport.csv");
  ASSERT_EQ(t.at("t").size(), 6u);
  double removed = 0, removed_class[2] = {0, 0};
  for (std::size_t r = 0; r < t.at("t").size(); ++r) {
    double count = 0, rate = 0;
    for (int c = 0; c < 2; ++c) {
      const double n = t.at("count_" + std::to_string(c))[r];
      const double kg_per_s = t.at("kg_per_s_" + std::to_string(c))[r];
      const double m = rho * M_PI / 6 * std::pow(diameters[c], 3);
      EXPECT_NEAR(kg_per_s * interval, n * m, 1e-9 * std::max(n * m, 1e-12)) << "row " << r;
      removed_class[c] += n;
      count += n;
      rate += kg_per_s;
    }
    EXPECT_EQ(t.at("total_count")[r], count);
    EXPECT_NEAR(t.at("total_kg_per_s")[r], rate, 1e-9 * rate);
    removed += count;
  }
  EXPECT_GT(removed_class[0], 0);
  EXPECT_GT(removed_class[1], 0);
  const double remaining = pour().at("count")[0];
  EXPECT_NEAR(remaining + removed, 100 + 500 * 0.3, 1.0);
  std::printf("feed and outlet: %.0f bodies removed (%.0f + %.0f per class), %.0f remain\n",
              removed, removed_class[0], removed_class[1], remaining);
}

TEST(PourCheck, FrozenBedHoldsStill) {
  struct Snapshot {
    std::map<double, std::array<double, 3>> frozen_at;  // body id -> position
    std::size_t bodies = 0;
    double frozen_speed = 0;
  };
  auto read = [](int index) {
    const std::string file = talus::test::case_output_dir() + "/bodies_" + std::to_string(index) + ".h5";
    std::vector<hsize_t> dims;
    const auto id = talus::test::read_hdf5_dataset(file, "/body_id", &dims);
    const auto frozen = talus::test::read_hdf5_dataset(file, "/frozen", &dims);
    const auto x = talus::test::read_hdf5_dataset(file, "/xyz", &dims);
    const auto v = talus::test::read_hdf5_dataset(file, "/velocity", &dims);
    Snapshot s;
    s.bodies = id.size();
    for (std::size_t p = 0; p < id.size(); ++p) {
      if (frozen[p] == 0) continue;
      s.frozen_at[id[p]] = {x[3 * p], x[3 * p + 1], x[3 * p + 2]};
      s.frozen_speed = std::max(s.frozen_speed, std::hypot(v[3 * p], v[3 * p + 1], v[3 * p + 2]));
    }
    return s;
  };
  const Snapshot a = read(4), b = read(6);  // t = 0.2 s and 0.3 s
  EXPECT_GT(a.frozen_at.size(), 20u);
  EXPECT_LT(a.frozen_at.size(), a.bodies);  // the rest keeps moving onto the frozen bed
  EXPECT_EQ(a.frozen_at, b.frozen_at);      // the same bodies, at the same places
  EXPECT_EQ(b.frozen_speed, 0.0);
  for (const auto &[id, x] : b.frozen_at) EXPECT_LT(x[2], 0.03) << "body " << id;
  std::printf("frozen bed: %zu of %zu bodies frozen and still\n", b.frozen_at.size(), b.bodies);
}
