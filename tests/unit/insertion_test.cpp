// Insertion (src/dem/insertion.cpp, src/dem/random.cpp): bodies never overlap (brute-force
// check of every pair of spheres of different bodies) and lie inside their box; batches follow the grading
// curve (each class within one body of its share); orientations are uniform on SO(3) (the mean
// rotation matrix of N uniform rotations is 0 with standard deviation sqrt(1/(3N)) per entry);
// the random state round-trips; the feed places rate * time bodies; the bed freezes below a
// height; bad options stop with a sentence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>

#include "talus/dem/insertion.hpp"
#include "test_support.hpp"

namespace {

using talus::dem::Box;
using talus::dem::Vec3;

// Sets options for one test and clears them afterwards.
struct ScopedOptions {
  using List = std::map<std::string, std::string>;
  explicit ScopedOptions(List o) : options(std::move(o)) {
    for (const auto &[k, v] : options) PetscOptionsSetValue(nullptr, k.c_str(), v.c_str());
  }
  ~ScopedOptions() {
    for (const auto &[k, v] : options) PetscOptionsClearValue(nullptr, k.c_str());
  }
  std::map<std::string, std::string> options;
};

// Largest overlap of two spheres of different bodies over all pairs (<= 0: none); with
// period_x > 0 between the nearest images along x.
double worst_overlap(const talus::dem::ParticleStore &s, double period_x = 0) {
  const auto &sp = s.spheres();
  double worst = -1;
  for (std::size_t i = 0; i < sp.size(); ++i)
    for (std::size_t j = i + 1; j < sp.size(); ++j) {
      if (sp.body[i] == sp.body[j]) continue;
      Vec3 d = sp.position[i] - sp.position[j];
      if (period_x > 0) d.x() -= period_x * std::round(d.x() / period_x);
      worst = std::max(worst, sp.radius[i] + sp.radius[j] - d.norm());
    }
  return worst;
}

// Spheres of 1 cm, density 2650.
class MonodisperseInsertion : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0), 0); }
  ScopedOptions options{ScopedOptions::List{{"-dem_size_diameters", "0.01"}}};
  talus::dem::ParticleStore store;
  talus::dem::Insertion ins;
};

}  // namespace

TEST_F(MonodisperseInsertion, BatchHasNoOverlapsAndStaysInside) {
  const Box box{Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1)};
  PetscInt placed = 0;
  ASSERT_EQ(ins.insert(&store, box, 400, Vec3::Zero(), &placed), 0);  // 21 % solids
  EXPECT_EQ(placed, 400);
  EXPECT_EQ(store.owned_bodies(), 400);
  EXPECT_LE(worst_overlap(store), 0.0);
  for (PetscInt i = 0; i < store.owned_bodies(); ++i) {
    const Vec3 &x = store.bodies().position[i];
    EXPECT_TRUE((x.array() >= 0.005).all() && (x.array() <= 0.095).all());
    EXPECT_EQ(store.bodies().id[i], i);
    EXPECT_NEAR(store.bodies().mass[i], 2650.0 * M_PI / 6 * 1e-6, 1e-15);
  }
  // A second batch in an overlapping box avoids the bodies already there.
  ASSERT_EQ(ins.insert(&store, Box{Vec3(0.05, 0, 0), Vec3(0.15, 0.1, 0.1)}, 200, Vec3::Zero(), &placed), 0);
  EXPECT_EQ(placed, 200);
  EXPECT_LE(worst_overlap(store), 0.0);
  EXPECT_EQ(ins.inserted(), 600);
}

// Periodic in x: spheres standing 1 mm inside the low x side reach 4 mm past the high one, where
// the batch's region (inset by a radius) ends; the batch avoids their images (without
// set_periodic this batch overlaps them by up to 2.4 mm) and its own across the side.
TEST_F(MonodisperseInsertion, PeriodicImagesAreAvoided) {
  const Box domain{Vec3(0, 0, 0), Vec3(0.05, 0.1, 0.1)};
  ins.set_periodic({true, false, false}, domain);
  talus::dem::NewBody b;
  b.diameter = 0.01;
  b.density = 2650.0;
  for (int j = 0; j < 10; ++j)
    for (int k = 0; k < 10; ++k) {
      b.id = 1000000 + 10 * j + k;
      b.position = Vec3(0.001, 0.005 + 0.0101 * j, 0.005 + 0.0101 * k);
      ASSERT_EQ(store.add_body(b), 0);
    }
  PetscInt placed = 0;
  ASSERT_EQ(ins.insert(&store, domain, 100, Vec3::Zero(), &placed), 0);
  EXPECT_EQ(placed, 100);
  EXPECT_LE(worst_overlap(store, 0.05), 0.0) << "largest overlap across the periodic side (m)";
}

TEST(Insertion, GradingCurveShapesAndOrientations) {
  // The gravel channel's five sizes with four shapes (papers 000/001).
  const std::string dir = std::string(TALUS_SOURCE_DIR) + "/cases/shapes/";
  setenv("TALUS_TEST_SHAPES", dir.c_str(), 1);
  ScopedOptions o(ScopedOptions::List{{"-dem_size_diameters", "0.04,0.05,0.07,0.09,0.12"},
                   {"-dem_size_mass_fractions", "0.1,0.2,0.3,0.25,0.15"},
                   {"-dem_shapes", "${TALUS_TEST_SHAPES}flat.shape, ${TALUS_TEST_SHAPES}elongated.shape,"
                                   "${TALUS_TEST_SHAPES}blocky.shape,${TALUS_TEST_SHAPES}rounded.shape"},
                   {"-dem_template_cells_per_diameter", "20"}});
  talus::dem::ParticleStore store;
  talus::dem::Insertion ins;
  ASSERT_EQ(ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0), 0);
  ASSERT_EQ(store.templates().size(), 5u);  // the sphere and the four shapes
  PetscInt placed = 0;
  const PetscInt n = 1500;
  ASSERT_EQ(ins.insert(&store, Box{Vec3(0, 0, 0), Vec3(6, 2, 1)}, n, Vec3::Zero(), &placed), 0);
  ASSERT_EQ(placed, n);
  EXPECT_LE(worst_overlap(store), 0.0);
  const auto &b = store.bodies();
  std::vector<double> count(5, 0), mass(5, 0);
  std::vector<int> shapes(5, 0);
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < b.size(); ++i) {
    count[b.size_class[i]] += 1;
    mass[b.size_class[i]] += b.mass[i];
    ++shapes[b.template_index[i]];
    mean += b.orientation[i].toRotationMatrix() / n;
  }
  const double total_mass = std::accumulate(mass.begin(), mass.end(), 0.0);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(count[k], n * ins.sizes().number_fractions[k], 1.0) << "class " << k;
    // one body more or less of class k moves its mass fraction by about m_k / M
    EXPECT_NEAR(mass[k] / total_mass, ins.sizes().mass_fractions[k],
                2.0 * mass[k] / count[k] / total_mass) << "class " << k;
  }
  EXPECT_EQ(shapes[0], 0);
  for (int s = 1; s < 5; ++s) EXPECT_NEAR(shapes[s], n / 4.0, 5 * std::sqrt(n * 0.25 * 0.75));
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 5 * std::sqrt(1.0 / (3.0 * n)));
}

TEST(Insertion, RandomStateRoundTripAndSeed) {
  talus::dem::Random a(7), b(7);
  for (int k = 0; k < 100; ++k) a.uniform();
  const std::string saved = a.state();
  std::vector<double> first;
  for (int k = 0; k < 10; ++k) first.push_back(a.uniform());
  ASSERT_EQ(b.set_state(saved), 0);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(b.uniform(), first[k]);
  EXPECT_EQ(talus::test::quietly([&] { return b.set_state("not a state"); }), PETSC_ERR_FILE_UNEXPECTED);
}

TEST(Insertion, FeedBatchesAndFreeze) {
  ScopedOptions o(ScopedOptions::List{{"-dem_size_diameters", "0.01"},
                   {"-dem_feed_rate", "2000"},
                   {"-dem_feed_box", "0,0,0.5,0.2,0.2,0.6"},
                   {"-dem_insert_box", "0,0,0,0.2,0.2,0.1"},
                   {"-dem_insert_count", "100"},
                   {"-dem_insert_batches", "3"},
                   {"-dem_insert_interval", "0.01"},
                   {"-dem_freeze_below", "0.05"},
                   {"-dem_freeze_time", "0.025"}});
  talus::dem::ParticleStore store;
  talus::dem::Insertion ins;
  ASSERT_EQ(ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0), 0);
  const double dt = 1e-3;
  PetscInt frozen_at_freeze = -1;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(ins.step(&store, k * dt, dt), 0);
    if (k == 25) {
      frozen_at_freeze = 0;
      for (PetscInt i = 0; i < store.owned_bodies(); ++i) {
        const bool frozen = store.bodies().flags[i] & talus::dem::kFrozen;
        EXPECT_EQ(frozen, store.bodies().position[i].z() < 0.05);
        frozen_at_freeze += frozen;
      }
    }
  }
  // 3 batches of 100 at t = 0, 0.01, 0.02 and 2000/s for 0.05 s (floating-point sums of dt
  // may leave the last body owed).
  EXPECT_NEAR(ins.inserted(), 300 + 100, 1);
  EXPECT_EQ(ins.inserted(), store.owned_bodies());
  EXPECT_GT(frozen_at_freeze, 100);
  EXPECT_LE(worst_overlap(store), 0.0);
}

TEST(Insertion, BadOptionsStopWithASentence) {
  talus::dem::ParticleStore store;
  {
    ScopedOptions o(ScopedOptions::List{{"-dem_size_diameters", "0.01,0.02"}, {"-dem_size_mass_fractions", "0.5,0.6"}});
    talus::dem::Insertion ins;
    EXPECT_EQ(talus::test::quietly([&] { return ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0); }), PETSC_ERR_USER_INPUT);
  }
  {
    ScopedOptions o(ScopedOptions::List{{"-dem_size_diameters", "0.01,0.02"}, {"-dem_size_mass_fractions", "1"}});
    talus::dem::Insertion ins;
    EXPECT_EQ(talus::test::quietly([&] { return ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0); }), PETSC_ERR_USER_INPUT);
  }
  {
    ScopedOptions o(ScopedOptions::List{{"-dem_insert_count", "10"}});
    talus::dem::Insertion ins;
    EXPECT_EQ(talus::test::quietly([&] { return ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0); }), PETSC_ERR_USER_INPUT);
  }
  {
    ScopedOptions o(ScopedOptions::List{{"-dem_insert_box", "0,0,0,1,-1,1"}});
    talus::dem::Insertion ins;
    EXPECT_EQ(talus::test::quietly([&] { return ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0); }), PETSC_ERR_USER_INPUT);
  }
  {
    ScopedOptions o(ScopedOptions::List{{"-dem_shapes", "sphere,/no/such.shape"}});
    talus::dem::Insertion ins;
    EXPECT_EQ(talus::test::quietly([&] { return ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0); }), PETSC_ERR_USER_INPUT);
  }
  {  // a full box: the batch cannot place all its bodies
    ScopedOptions o(ScopedOptions::List{{"-dem_insert_box", "0,0,0,0.05,0.05,0.05"}, {"-dem_insert_count", "1000"},
                     {"-dem_insert_max_attempts", "20"}});
    talus::dem::Insertion ins;
    ASSERT_EQ(ins.setup(PETSC_COMM_WORLD, &store, 0, 2650.0), 0);
    EXPECT_EQ(talus::test::quietly([&] { return ins.step(&store, 0.0, 1e-3); }), PETSC_ERR_USER_INPUT);
  }
}

// A run restored from the insertion's checkpoint state places the same bodies as the run that
// went on without stopping.
TEST(Insertion, CheckpointStateContinuesIdentically) {
  ScopedOptions o(ScopedOptions::List{{"-dem_size_diameters", "0.01,0.02"},
                                      {"-dem_size_mass_fractions", "0.5,0.5"}});
  const Box box{Vec3(0, 0, 0), Vec3(0.2, 0.2, 0.2)};
  talus::dem::ParticleStore a_store, b_store;
  talus::dem::Insertion a, b;
  ASSERT_EQ(a.setup(PETSC_COMM_WORLD, &a_store, 0, 2650.0), 0);
  ASSERT_EQ(b.setup(PETSC_COMM_WORLD, &b_store, 0, 2650.0), 0);
  PetscInt placed;
  ASSERT_EQ(a.insert(&a_store, box, 50, Vec3::Zero(), &placed), 0);
  const std::string state = a.random_state();
  const auto counters = a.counters();
  ASSERT_EQ(b.restore(state, counters), 0);
  b_store = a_store;  // the bodies come back through the particle checkpoint
  ASSERT_EQ(a.insert(&a_store, box, 50, Vec3::Zero(), &placed), 0);
  ASSERT_EQ(b.insert(&b_store, box, 50, Vec3::Zero(), &placed), 0);
  ASSERT_EQ(a_store.owned_bodies(), b_store.owned_bodies());
  for (PetscInt i = 0; i < a_store.owned_bodies(); ++i) {
    EXPECT_EQ(a_store.bodies().id[i], b_store.bodies().id[i]);
    EXPECT_EQ(a_store.bodies().position[i], b_store.bodies().position[i]);
    EXPECT_EQ(a_store.bodies().size_class[i], b_store.bodies().size_class[i]);
  }
  EXPECT_EQ(talus::test::quietly([&] { return b.restore(state, std::span(counters).first(4)); }),
            PETSC_ERR_FILE_UNEXPECTED);
}
