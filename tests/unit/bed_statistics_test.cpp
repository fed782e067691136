// Bed statistics (src/diagnostics/bed_statistics.cpp): exact slice volumes against the sphere
// and spherical-cap formulas, the profile integral equal to the grains' volume to round-off, a
// simple cubic packing giving pi/6 in every bin, the surface of a synthetic profile, the
// Couette Reynolds and Shields numbers against hand values from the paper's parameters, mean
// heights per class, and the tracked-grain choice (order, ids) and x unwrapping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "talus/diagnostics/bed_statistics.hpp"
#include "test_support.hpp"

namespace {

using talus::dem::Vec3;
using namespace talus::diagnostics;

void add(talus::dem::ParticleStore *s, std::int64_t id, int cls, double d, Vec3 x,
         Vec3 v = Vec3::Zero()) {
  talus::dem::NewBody b;
  b.id = id;
  b.size_class = cls;
  b.diameter = d;
  b.density = 2500;
  b.position = x;
  b.velocity = v;
  ASSERT_EQ(s->add_body(b), 0);
}

}  // namespace

TEST(BedStatistics, SliceVolumeIsExact) {
  const double r = 1.5e-3, zc = 0.01, full = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(sphere_slice_volume(zc, r, 0.0, 1.0), full, 1e-14 * full);
  EXPECT_NEAR(sphere_slice_volume(zc, r, zc, 1.0), 0.5 * full, 1e-14 * full);
  EXPECT_EQ(sphere_slice_volume(zc, r, zc + r, 1.0), 0.0);
  EXPECT_EQ(sphere_slice_volume(zc, r, 0.0, zc - r), 0.0);
  // A cap of height h: pi h^2 (3 r - h) / 3.
  for (double h : {0.1 * r, 0.7 * r, 1.3 * r}) {
    const double cap = M_PI * h * h * (3 * r - h) / 3;
    EXPECT_NEAR(sphere_slice_volume(zc, r, zc + r - h, 1.0), cap, 1e-14 * full) << h;
    EXPECT_NEAR(sphere_slice_volume(zc, r, 0.0, zc - r + h), cap, 1e-14 * full) << h;
  }
}

TEST(BedStatistics, ProfileIntegratesToGrainVolume) {
  // 300 grains of two sizes at random heights, some sticking out of [0, 0.03] at both ends.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  talus::dem::ParticleStore store;
  double volume[2] = {0, 0};
  const double d[2] = {2e-3, 3e-3};
  for (int p = 0; p < 300; ++p) {
    const int c = p % 3 == 0;
    add(&store, p, c, d[c], Vec3(0.1 * unit(rng), 0.04 * unit(rng), -0.002 + 0.034 * unit(rng)),
        Vec3(0.05, 0, 0));
    volume[c] += M_PI * std::pow(d[c], 3) / 6;
  }
  BedProfiles profiles;
  const double area = 0.1 * 0.04;
  ASSERT_EQ(profiles.setup(PETSC_COMM_WORLD, 0.0, 0.03, 40, area, 2), 0);
  profiles.add_sample(owned_grains(store));
  profiles.add_sample(owned_grains(store));
  BedProfiles::Result r;
  ASSERT_EQ(profiles.result(&r), 0);
  EXPECT_EQ(r.samples, 2);
  double total = 0, by_class[2] = {0, 0};
  for (std::size_t b = 0; b < r.z.size(); ++b) {
    total += r.phi[b] * area * profiles.bin_height();
    for (int c = 0; c < 2; ++c) by_class[c] += r.phi_class[c][b] * area * profiles.bin_height();
    if (r.phi[b] > 0) {
      EXPECT_NEAR(r.velocity[b], 0.05, 1e-15) << b;
    }
  }
  EXPECT_NEAR(total, volume[0] + volume[1], 1e-13 * total);
  EXPECT_NEAR(by_class[0], volume[0], 1e-13 * total);
  EXPECT_NEAR(by_class[1], volume[1], 1e-13 * total);
}

TEST(BedStatistics, SimpleCubicPackingIsPiOverSix) {
  // Spheres of diameter d on a simple cubic lattice of spacing d, 10 x 4 x 6: every bin of
  // height d centred on a layer holds one sphere per d^2, phi = pi / 6; bins of d / 2 as well
  // (the two halves of a sphere are equal).
  const double d = 2e-3;
  talus::dem::ParticleStore store;
  std::int64_t id = 0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 6; ++k)
        add(&store, id++, 0, d, Vec3((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d),
            Vec3(1e-3 * k, 0, 0));
  for (int per_layer : {1, 2}) {
    BedProfiles profiles;
    ASSERT_EQ(profiles.setup(PETSC_COMM_WORLD, 0.0, 6 * d, 6 * per_layer, 40 * d * d, 1), 0);
    profiles.add_sample(owned_grains(store));
    BedProfiles::Result r;
    ASSERT_EQ(profiles.result(&r), 0);
    for (std::size_t b = 0; b < r.z.size(); ++b) {
      EXPECT_NEAR(r.phi[b], M_PI / 6, 1e-13) << per_layer << " " << b;
      EXPECT_NEAR(r.velocity[b], 1e-3 * (b / per_layer), 1e-15);
    }
  }
}

TEST(BedStatistics, SurfaceOfSyntheticProfile) {
  // phi = 0.6 up to 24 mm, falling linearly to 0 at 26 mm: half the bulk at 25 mm.
  std::vector<double> z, phi;
  const double dz = 0.25e-3;
  for (int b = 0; b < 120; ++b) {
    z.push_back((b + 0.5) * dz);
    phi.push_back(z.back() < 0.024 ? 0.6 : std::max(0.0, 0.6 * (0.026 - z.back()) / 0.002));
  }
  double surface, bulk;
  ASSERT_EQ(bed_surface_height(z, phi, dz, &surface, &bulk), 0);
  EXPECT_NEAR(bulk, 0.6, 1e-12);
  EXPECT_NEAR(surface, 0.025, 1e-9);
  std::vector<double> empty(z.size(), 0.0);
  EXPECT_NE(talus::test::quietly([&] { return bed_surface_height(z, empty, dz, &surface, &bulk); }),
            0);
}

TEST(BedStatistics, CouetteNumbersHandValues) {
  // tau_b = rho_f nu u / h; Re = u h / nu; theta = tau_b / ((rho_p - rho_f) g d), computed by
  // hand from the paper's parameters (Sec. 2.3).
  const auto six = couette_numbers(0.083, 0.006, 6e-4, 1400, 2500, 9.81, 0.002);
  EXPECT_NEAR(six.shear_stress, 11.62, 1e-10);  // 1400 * 6e-4 * 0.083 / 0.006
  EXPECT_NEAR(six.reynolds, 0.83, 1e-12);
  EXPECT_NEAR(six.shields, 11.62 / (1100 * 9.81 * 0.002), 1e-12);  // 0.53846
  const auto seven = couette_numbers(0.083, 0.007, 6e-4, 1400, 2500, 9.81, 0.002);
  EXPECT_NEAR(seven.reynolds, 0.968333333, 1e-8);
  EXPECT_NEAR(seven.shields, 9.96 / 21.582, 1e-10);  // 0.46150
}

TEST(BedStatistics, MeanHeightsAndTrackedGrains) {
  talus::dem::ParticleStore store;
  // Class 0 at z = 1, 3 mm; class 1 (coarse) at 5, 9, 13, 17, 21 mm on a line at x = 50 mm.
  add(&store, 10, 0, 2e-3, Vec3(0.05, 0.02, 0.001));
  add(&store, 11, 0, 2e-3, Vec3(0.05, 0.02, 0.003));
  for (int k = 0; k < 5; ++k) add(&store, 20 + k, 1, 3e-3, Vec3(0.05, 0.02, 0.005 + 0.004 * k));
  std::vector<double> height;
  std::vector<PetscInt> count;
  ASSERT_EQ(mean_heights(PETSC_COMM_WORLD, owned_grains(store), 2, &height, &count), 0);
  EXPECT_EQ(count[0], 2);
  EXPECT_EQ(count[1], 5);
  EXPECT_NEAR(height[0], 0.002, 1e-15);
  EXPECT_NEAR(height[1], 0.013, 1e-15);

  // Surface 22 mm, half of the bed 11 mm, 2 grains: targets 19.25 and 13.75 mm -> ids 24, 22.
  TrackedGrains tracked;
  ASSERT_EQ(tracked.select(PETSC_COMM_WORLD, &store, 1, 2, 0.05, 0.02, 0.022, 0.011, 0.1), 0);
  ASSERT_EQ(tracked.ids().size(), 2u);
  EXPECT_EQ(tracked.ids()[0], 24);
  EXPECT_EQ(tracked.ids()[1], 22);
  const auto &b = store.bodies();
  for (PetscInt p = 0; p < store.owned_bodies(); ++p)
    EXPECT_EQ((b.flags[p] & talus::dem::kTracked) != 0, b.id[p] == 24 || b.id[p] == 22);

  // Grain 24 crosses the periodic side x = 0.1 -> 0: its unwrapped x keeps growing.
  std::vector<std::vector<double>> rows;
  store.bodies().position[6].x() = 0.098;
  ASSERT_EQ(tracked.record(0.0, store, &rows), 0);
  store.bodies().position[6].x() = 0.001;
  ASSERT_EQ(tracked.record(1.0, store, &rows), 0);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0][1], 1);   // grain number
  EXPECT_EQ(rows[0][2], 24);  // id
  EXPECT_NEAR(rows[2][3], 0.101, 1e-15);
  EXPECT_NEAR(rows[3][3], 0.05, 1e-15);
  EXPECT_NEAR(rows[2][5], 0.021, 1e-15);

  // Asking for more coarse grains than there are is an error.
  TrackedGrains too_many;
  EXPECT_NE(talus::test::quietly([&] {
              return too_many.select(PETSC_COMM_WORLD, &store, 1, 6, 0.05, 0.02, 0.022, 0.011, 0.1);
            }),
            0);
}

TEST(BedStatistics, TrackedGrainsNumberedFromTheTop) {
  // Target 1 (19.25 mm) takes A at 18.5 mm on the line; target 2 (13.75 mm) then takes B at
  // 19.5 mm, 5 mm off the line (7.6 mm away, D at 5 mm is 8.75 mm away): B is higher, so B is
  // grain 1.
  talus::dem::ParticleStore store;
  add(&store, 1, 1, 3e-3, Vec3(0.05, 0.02, 0.0185));   // A
  add(&store, 2, 1, 3e-3, Vec3(0.055, 0.02, 0.0195));  // B
  add(&store, 3, 1, 3e-3, Vec3(0.05, 0.02, 0.005));    // D
  TrackedGrains tracked;
  ASSERT_EQ(tracked.select(PETSC_COMM_WORLD, &store, 1, 2, 0.05, 0.02, 0.022, 0.011, 0.1), 0);
  ASSERT_EQ(tracked.ids().size(), 2u);
  EXPECT_EQ(tracked.ids()[0], 2);
  EXPECT_EQ(tracked.ids()[1], 1);
}
