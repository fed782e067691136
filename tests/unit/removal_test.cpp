// Removal (src/dem/removal.cpp): bodies entering an outlet are removed and counted per size
// class, transport.csv gives count and kg/s per class per interval (hand-computed here from the
// masses of the bodies moved into the outlet); a body leaving the domain elsewhere stops the
// run naming it; the global body count is checked.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "talus/dem/lanes.hpp"
#include "talus/dem/removal.hpp"
#include "test_support.hpp"

namespace {

using talus::dem::Box;
using talus::dem::Vec3;

void add(talus::dem::ParticleStore *s, std::int64_t id, int cls, double d, Vec3 x) {
  talus::dem::NewBody b;
  b.id = id;
  b.size_class = cls;
  b.diameter = d;
  b.density = 2650;
  b.position = x;
  ASSERT_EQ(s->add_body(b), 0);
}

}  // namespace

TEST(Removal, OutletCountsPerClassAndTransportRate) {
  const std::string dir = (std::filesystem::temp_directory_path() / "talus_removal_test").string();
  std::filesystem::create_directories(dir);
  PetscOptionsSetValue(nullptr, "-dem_outlet_boxes", "0.9,0,0,1,1,1");
  PetscOptionsSetValue(nullptr, "-dem_transport_interval", "0.5");
  talus::dem::SizeDistribution sizes;
  ASSERT_EQ(sizes.set(PETSC_COMM_WORLD, {0.01, 0.02}, {0.5, 0.5}), 0);
  talus::dem::Removal removal;
  ASSERT_EQ(removal.setup(PETSC_COMM_WORLD, sizes, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, dir), 0);
  PetscOptionsClearValue(nullptr, "-dem_outlet_boxes");
  PetscOptionsClearValue(nullptr, "-dem_transport_interval");

  talus::dem::ParticleStore store;
  for (int k = 0; k < 6; ++k) add(&store, k, k % 2, k % 2 ? 0.02 : 0.01, Vec3(0.1 + 0.1 * k, 0.5, 0.5));
  ASSERT_EQ(removal.step(&store, 0.25), 0);
  EXPECT_EQ(store.owned_bodies(), 6);
  // Bodies 1 (class 1) and 4 (class 0) reach the outlet before t = 0.5, body 5 (class 1) after.
  store.bodies().position[1].x() = 0.95;
  store.bodies().position[4].x() = 0.95;
  ASSERT_EQ(removal.step(&store, 0.5), 0);
  EXPECT_EQ(store.owned_bodies(), 4);
  EXPECT_EQ(removal.removed(), 2);
  ASSERT_EQ(talus::dem::check_body_count(PETSC_COMM_WORLD, store, 6, removal.removed(), 0.5), 0);
  store.bodies().position[3].x() = 0.99;  // body 5 now sits at index 3
  ASSERT_EQ(removal.step(&store, 0.8), 0);
  ASSERT_EQ(removal.finish(0.8), 0);
  EXPECT_EQ(removal.removed(), 3);
  EXPECT_EQ(removal.removed_per_class(), (std::vector<PetscInt>{1, 2}));

  const double m0 = 2650 * M_PI / 6 * 1e-6, m1 = 2650 * M_PI / 6 * 8e-6;
  const auto csv = talus::test::read_csv(dir + "/transport.csv");
  ASSERT_EQ(csv.at("t").size(), 2u);
  EXPECT_DOUBLE_EQ(csv.at("t")[0], 0.5);
  EXPECT_EQ(csv.at("count_0")[0], 1);
  EXPECT_EQ(csv.at("count_1")[0], 1);
  EXPECT_NEAR(csv.at("kg_per_s_0")[0], m0 / 0.5, 1e-10);  // the CSV keeps 10 digits
  EXPECT_NEAR(csv.at("kg_per_s_1")[0], m1 / 0.5, 1e-10);  // the CSV keeps 10 digits
  EXPECT_NEAR(csv.at("total_kg_per_s")[0], (m0 + m1) / 0.5, 1e-10);  // the CSV keeps 10 digits
  EXPECT_EQ(csv.at("count_1")[1], 1);
  EXPECT_NEAR(csv.at("kg_per_s_1")[1], m1 / 0.3, 1e-9);
  EXPECT_EQ(csv.at("total_count")[1], 1);
}

TEST(Removal, BodyLeavingElsewhereIsAnErrorAndCountsAreChecked) {
  talus::dem::SizeDistribution sizes;
  ASSERT_EQ(sizes.set(PETSC_COMM_WORLD, {0.01}, {1.0}), 0);
  talus::dem::Removal removal;
  ASSERT_EQ(removal.setup(PETSC_COMM_WORLD, sizes, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, "unused"), 0);
  talus::dem::ParticleStore store;
  add(&store, 0, 0, 0.01, Vec3(0.5, 0.5, 0.5));
  add(&store, 1, 0, 0.01, Vec3(0.5, 0.5, -0.1));  // below the floor
  EXPECT_EQ(talus::test::quietly([&] { return removal.step(&store, 0.1); }), PETSC_ERR_NOT_CONVERGED);
  EXPECT_EQ(talus::test::quietly([&] { return talus::dem::check_body_count(PETSC_COMM_WORLD, store, 3, 0, 0.1); }),
            PETSC_ERR_PLIB);
}

// Without outlets Removal::step bounds four centres at a time: a lost body is found in any place
// of a packet and in the tail, outside the domain along any axis or with a non-finite centre, in
// the SSE2 and the AVX2 code.
TEST(Removal, LostBodyIsFoundWhereverItSits) {
  talus::dem::SizeDistribution sizes;
  ASSERT_EQ(sizes.set(PETSC_COMM_WORLD, {0.01}, {1.0}), 0);
  const Vec3 lost[] = {Vec3(0.5, 1.2, 0.5), Vec3(-0.1, 0.5, 0.5), Vec3(0.5, 0.5, 1.5),
                       Vec3(0.5, 0.5, std::nan("")), Vec3(HUGE_VAL, 0.5, 0.5)};
  talus::dem::lanes::for_each_packet_width([&](int) {
    for (int n = 1; n <= 9; ++n)
      for (int k = -1; k < n; ++k)
        for (const Vec3 &x : lost) {
          talus::dem::Removal removal;
          ASSERT_EQ(removal.setup(PETSC_COMM_WORLD, sizes, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)}, "unused"), 0);
          talus::dem::ParticleStore store;
          for (int i = 0; i < n; ++i)
            add(&store, i, 0, 0.01, i == k ? x : Vec3(0.05 + 0.1 * i, 0.5, 0.95 - 0.1 * i));
          const PetscErrorCode expected = k < 0 ? PETSC_SUCCESS : PETSC_ERR_NOT_CONVERGED;
          EXPECT_EQ(talus::test::quietly([&] { return removal.step(&store, 0.1); }), expected)
              << n << " bodies, lost one " << k;
        }
  });
}

TEST(Removal, BadOutletBoxes) {
  talus::dem::SizeDistribution sizes;
  ASSERT_EQ(sizes.set(PETSC_COMM_WORLD, {0.01}, {1.0}), 0);
  PetscOptionsSetValue(nullptr, "-dem_outlet_boxes", "0,0,0,1,1");
  talus::dem::Removal a;
  EXPECT_EQ(talus::test::quietly([&] { return a.setup(PETSC_COMM_WORLD, sizes, Box{}, "unused"); }), PETSC_ERR_USER_INPUT);
  PetscOptionsSetValue(nullptr, "-dem_outlet_boxes", "0,0,0,1,1,-1");
  talus::dem::Removal b;
  EXPECT_EQ(talus::test::quietly([&] { return b.setup(PETSC_COMM_WORLD, sizes, Box{}, "unused"); }), PETSC_ERR_USER_INPUT);
  PetscOptionsClearValue(nullptr, "-dem_outlet_boxes");
}
