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
//    0.2 s) comes to rest: at t = 1.6 s the grains' speeds with their spin,
//    sqrt(v^2 + 2/5 r^2 w^2), have their median and their upper quartile below
//    1e-5 sqrt(g d) = 3.1 um/s (at most 74 of the 300 grains move faster). sqrt(g d) is the
//    speed a grain gains falling its own diameter, the scale of every motion in a bed under
//    gravity. Not the rms: without rolling resistance (the Couette paper 004 gives its grains
//    none), rolling without slip costs nothing, and depending on the seed and on rounding a few
//    grains keep it up for seconds (a grain rolling across the floor in a gap of the bottom
//    layer, one rocking in a groove between two others, at 0.1-9 mm/s; their neighbours stay
//    slightly stirred), and they set the rms. Measured over 28 runs (seeds 1-12 and the case's,
//    each at -dem_skin_fraction 0.4 and 0.3; the case's seed with the velocity kick by a stored
//    1/m at both skins): 0-33 grains above the limit (median 2), rms up to 5.6e-4 m/s (the
//    case's seed: 5.5e-12 m/s at skin 0.4 with F/m, 1.6e-4 m/s from 16 grains at skin 0.3 with
//    1/m), the median at most 4.0e-7 m/s, the upper quartile at most 1.2e-6 m/s: margins 7.7x
//    and 2.6x (and 74 grains against 33 at most). With passive contacts the KE of a bed at rest
//    decays exponentially; the old Coulomb reset, which stored the dashpot's force as spring
//    displacement (include/talus/dem/contact_model.hpp), pumped energy in at every contact
//    whose slip reverses, all through the bed, and held it at 2.9e-5 m/s rms (9e-5 sqrt(g d))
//    from 1.0 s on, indefinitely (its median and quartile were not measured). A bound of
//    1e-3 sqrt(g d) would not tell them apart.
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
  const double d = 0.01, g = 9.81, limit = 1e-5 * std::sqrt(g * d);
  EXPECT_EQ(s.at("bodies").back(), 300);
  EXPECT_GE(s.at("t").back(), 1.6 - 1e-9);
  // Each grain's speed with its spin, sqrt(v^2 + 2/5 r^2 w^2) (2 KE / m of a sphere), in the
  // final snapshot (t = 1.6 s).
  const std::string file = talus::test::case_output_dir() + "/bodies_1.h5";
  std::vector<hsize_t> dims;
  const auto v = talus::test::read_hdf5_dataset(file, "/velocity", &dims);
  const auto w = talus::test::read_hdf5_dataset(file, "/angular_velocity", &dims);
  std::vector<double> speed(v.size() / 3);
  double sum2 = 0;
  for (std::size_t p = 0; p < speed.size(); ++p) {
    const double v2 = v[3 * p] * v[3 * p] + v[3 * p + 1] * v[3 * p + 1] + v[3 * p + 2] * v[3 * p + 2];
    const double w2 = w[3 * p] * w[3 * p] + w[3 * p + 1] * w[3 * p + 1] + w[3 * p + 2] * w[3 * p + 2];
    speed[p] = std::sqrt(v2 + 0.4 * 0.25 * d * d * w2);
    sum2 += speed[p] * speed[p];
  }
  ASSERT_EQ(speed.size(), 300u);
  std::sort(speed.begin(), speed.end());
  const double median = speed[speed.size() / 2], quartile = speed[3 * speed.size() / 4];
  const auto moving = std::count_if(speed.begin(), speed.end(), [&](double u) { return u > limit; });
  EXPECT_LT(median, limit);
  EXPECT_LT(quartile, limit);
  std::printf("damped frictional bed: median grain speed %.3g m/s, upper quartile %.3g m/s (limit "
              "%.3g m/s), rms %.3g m/s, %td grains above the limit, fastest %.3g m/s\n",
              median, quartile, limit, std::sqrt(sum2 / speed.size()), moving, speed.back());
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
