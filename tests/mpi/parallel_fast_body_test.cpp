// A body much faster than the halo is wide (include/talus/parallel/dem_exchange.hpp, the
// rebuild decision of DemSystem::step): a sphere flying at 300 m/s along a box periodic in x
// and split into slabs along x moves 0.3 m per step, more than a whole subdomain (0.8 m / P),
// so between two steps it skips ranks and wraps around the period. It is never lost: every
// step the global count is 2 (with a sphere at rest), the rank that holds it is the owner of
// its position (migration finds the owner from the global cuts, not from the neighbours), and
// its position is the free flight x0 + v t wrapped into the box, to rounding. The rebuild
// decision sees the motion before the drift, so every step rebuilds the halo.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/dem/system.hpp"
#include "talus/parallel/dem_exchange.hpp"

using namespace talus;
using dem::Vec3;

TEST(ParallelFastBody, CrossesWholeSubdomainsAndIsNeverLost) {
  MPI_Comm comm = PETSC_COMM_WORLD;
  PetscMPIInt rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // The step limit scaled away: the point is a step much longer than the halo is wide.
  ASSERT_EQ(PetscOptionsInsertString(nullptr, "-dem_dt_contact_fraction 1e6 -dem_dt_rayleigh_fraction 1e6 "
                                              "-dem_dt_dashpot_contacts 1e-12"), 0);
  dem::DemSystem system;
  ASSERT_EQ(system.setup_from_options(comm), 0);
  ASSERT_EQ(PetscOptionsClearValue(nullptr, "-dem_dt_contact_fraction"), 0);
  ASSERT_EQ(PetscOptionsClearValue(nullptr, "-dem_dt_rayleigh_fraction"), 0);
  ASSERT_EQ(PetscOptionsClearValue(nullptr, "-dem_dt_dashpot_contacts"), 0);
  system.set_gravity(Vec3::Zero());
  const Vec3 length(0.8, 0.2, 0.2);
  std::vector<PetscInt> slabs(size, 40 / size);
  slabs.back() += 40 % size;
  parallel::Decomposition dec;
  ASSERT_EQ(dec.setup_box(comm, Vec3::Zero(), length, {true, false, false}, {slabs, {4}, {4}}, {40, 4, 4}), 0);
  const double rho = system.materials().material(0).density;
  const Vec3 x0(0.05, 0.1, 0.1), v(300.0, 0.0, 0.0);
  for (std::int64_t id : {0, 1}) {
    dem::NewBody b;
    b.id = id;
    b.diameter = 0.02;
    b.density = rho;
    b.position = id == 0 ? x0 : Vec3(0.4, 0.15, 0.15);
    b.velocity = id == 0 ? v : Vec3::Zero();
    if (dec.owner(b.position) == rank) {
      ASSERT_EQ(system.particles().add_body(b), 0);
    }
  }
  parallel::DemExchange exchange;
  ASSERT_EQ(exchange.setup(dec), 0);
  ASSERT_EQ(parallel::initial_rebuild(system, exchange, 0), 0);
  parallel::connect(system, exchange);
  const double dt = 1e-3;
  const int steps = 20;
  for (int s = 1; s <= steps; ++s) {
    ASSERT_EQ(system.step(dt), 0);
    const auto &B = system.particles().bodies();
    long long local[2] = {system.particles().owned_bodies(), 0}, global[2];
    for (PetscInt b = 0; b < system.particles().owned_bodies(); ++b) {
      EXPECT_EQ(dec.owner(dec.wrap(B.position[b])), rank) << "body " << B.id[b] << " at step " << s;
      if (B.id[b] != 0) continue;
      local[1] = 1;
      const double expected = std::fmod(x0.x() + v.x() * s * dt, length.x());
      EXPECT_NEAR(dec.wrap(B.position[b]).x(), expected, 1e-9) << "at step " << s;
    }
    MPI_Allreduce(local, global, 2, MPI_LONG_LONG, MPI_SUM, comm);
    ASSERT_EQ(global[0], 2) << "bodies at step " << s;
    ASSERT_EQ(global[1], 1) << "the fast body at step " << s;
  }
  EXPECT_GE(exchange.stats().rebuilds, steps);
}
