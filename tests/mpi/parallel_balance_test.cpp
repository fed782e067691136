// Load balance (include/talus/parallel/balance.hpp): spheres packed into the lowest fifth of a
// channel along x. With an even split of cells the first rank holds most of the work; the
// balanced ranges bring max/mean work per rank close to 1 (bounded by the work of one cell
// slab, which a contiguous split cannot divide), and the bodies migrate to the new owners.
#include <gtest/gtest.h>

#include <random>

#include "parallel_test_bodies.hpp"
#include "talus/parallel/balance.hpp"
#include "talus/parallel/migration.hpp"

using namespace talus;
using talus::test::Vec3;

namespace {
// `count` spheres (shared evenly by the ranks) in the lowest fifth of the 4 m channel along x,
// migrated to their owners, and the balance options every test here uses.
void pack_channel_inlet(const parallel::Decomposition &dec, int count, unsigned seed,
                        dem::ParticleStore *store, parallel::BalanceOptions *options) {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  std::mt19937_64 rng(seed + rank);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < count / size; ++k) {
    dem::NewBody b;
    b.id = rank * 100000 + k;
    b.diameter = 0.02;
    b.density = 2650;
    b.position = Vec3(0.8 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    ASSERT_EQ(store->add_body(b), 0);
  }
  ASSERT_EQ(parallel::migrate(dec, *store, nullptr, 0), 0);
  options->axis = 0;
  options->sphere_cost = 5.0;
}
}  // namespace

TEST(ParallelBalance, RangesFollowTheParticles) {
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  parallel::Decomposition dec;
  ASSERT_EQ(dec.setup_box(PETSC_COMM_WORLD, Vec3::Zero(), Vec3(4.0, 0.5, 0.5), {false, false, false},
                          {std::vector<PetscInt>(size, 48 / size), {}, {}}, {48 / size * size, 6, 6}),
            0);
  dem::ParticleStore store;
  parallel::BalanceOptions options;
  ASSERT_NO_FATAL_FAILURE(pack_channel_inlet(dec, 1500, 5, &store, &options));
  parallel::BalanceReport report;
  ASSERT_EQ(parallel::rebalance(dec, store, options, &report), 0);
  PetscInt total = 0;
  for (PetscInt r : dec.ranges(0)) {
    EXPECT_GE(r, 1);
    total += r;
  }
  EXPECT_EQ(total, dec.cells()[0]);
  parallel::MigrationStats stats;
  ASSERT_EQ(parallel::migrate(dec, store, nullptr, 1, &stats), 0);
  EXPECT_EQ(stats.global_bodies, 1500 / size * size);
  PetscReal measured;
  ASSERT_EQ(parallel::work_imbalance(dec, store, options.sphere_cost, &measured), 0);
  EXPECT_NEAR(measured, report.imbalance_after, 1e-12);
  if (size == 1) {
    EXPECT_DOUBLE_EQ(report.imbalance_before, 1.0);
    EXPECT_DOUBLE_EQ(report.imbalance_after, 1.0);
  } else {
    EXPECT_GT(report.imbalance_before, 1.5);  // rank 0 holds every sphere
    // One slab holds about 36 cells + 5 * 1500/4 spheres of a total 1728 + 5 * 1500: the split
    // is even up to a slab or so.
    EXPECT_LT(report.imbalance_after, 1.0 + 0.4 * size / 2.0);
    EXPECT_LT(report.imbalance_after, report.imbalance_before);
  }
}

// The same spheres in a channel with a fluid grid (48 x 6 x 6 cells): rebalance_grid gives the
// balanced ranges to the grid, whose cell and face DMDAs are re-created with them (faces: the
// last rank also owns the closing face), and the decomposition follows the new cell DMDA.
TEST(ParallelBalance, FluidGridTakesTheBalancedRanges) {
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  ASSERT_EQ(PetscOptionsInsertString(nullptr, "-domain_length 4,0.5,0.5 -grid_cells 48,6,6"), 0);
  grid::Grid grid;
  ASSERT_EQ(grid.setup(PETSC_COMM_WORLD), 0);
  ASSERT_EQ(PetscOptionsClearValue(nullptr, "-domain_length"), 0);
  ASSERT_EQ(PetscOptionsClearValue(nullptr, "-grid_cells"), 0);
  parallel::Decomposition dec;
  ASSERT_EQ(dec.setup_from_dmda(grid.cell_dm(), Vec3::Zero(), Vec3(4.0, 0.5, 0.5)), 0);
  dem::ParticleStore store;
  parallel::BalanceOptions options;
  ASSERT_NO_FATAL_FAILURE(pack_channel_inlet(dec, 1200, 11, &store, &options));
  parallel::BalanceReport report;
  ASSERT_EQ(parallel::rebalance_grid(grid, dec, store, options, &report), 0);
  EXPECT_EQ(dec.dmda(), grid.cell_dm());
  const PetscInt *lx, *ly, *lz, *fx;
  PetscInt px, py, pz;
  ASSERT_EQ(DMDAGetInfo(grid.cell_dm(), nullptr, nullptr, nullptr, nullptr, &px, &py, &pz, nullptr,
                        nullptr, nullptr, nullptr, nullptr, nullptr), 0);
  ASSERT_EQ(DMDAGetOwnershipRanges(grid.cell_dm(), &lx, &ly, &lz), 0);
  ASSERT_EQ(DMDAGetOwnershipRanges(grid.face_dm(0), &fx, nullptr, nullptr), 0);
  ASSERT_EQ(px, static_cast<PetscInt>(dec.ranges(0).size()));
  for (PetscInt p = 0; p < px; ++p) {
    EXPECT_EQ(lx[p], dec.ranges(0)[p]);
    EXPECT_GE(lx[p], 2);  // the fluid stencils' minimum
    EXPECT_EQ(fx[p], lx[p] + (p == px - 1 ? 1 : 0));
  }
  parallel::MigrationStats stats;
  ASSERT_EQ(parallel::migrate(dec, store, nullptr, 1, &stats), 0);
  EXPECT_EQ(stats.global_bodies, 1200 / size * size);
  PetscReal measured;
  ASSERT_EQ(parallel::work_imbalance(dec, store, options.sphere_cost, &measured), 0);
  EXPECT_NEAR(measured, report.imbalance_after, 1e-12);
  if (px > 1) {
    EXPECT_LT(report.imbalance_after, report.imbalance_before);
  }
}
