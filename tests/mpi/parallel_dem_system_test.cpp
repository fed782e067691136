// The DEM system of the dem part (Hertz-Mindlin contacts, plane walls, velocity Verlet) run
// across ranks through connect(system, exchange) (include/talus/parallel/dem_exchange.hpp):
// a pour of spheres under gravity in a closed box and in a box periodic in x. Every step the
// body count is conserved, and the total momentum and kinetic energy match the one-rank run
// to 1e-10 relative over 300 steps (issue 4; later, rounding differences grow chaotically).
// The DEM's own skin and rebuild decision (DemSystem::step) are used, as in the scenes.
#include <gtest/gtest.h>

#include <random>

#include "talus/dem/system.hpp"
#include "talus/dem/walls.hpp"
#include "parallel_pour_fixture.hpp"
#include "talus/parallel/dem_exchange.hpp"

using namespace talus;
using dem::Vec3;

namespace {

PetscErrorCode pour(MPI_Comm comm, bool periodic_x, int steps, test::PourSeries *out) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  MPI_Comm_rank(comm, &rank);
  PetscCall(PetscOptionsInsertString(nullptr, "-dem_material_particle_E 1e7 -dem_material_wall_E 1e7"));
  dem::DemSystem system;
  PetscCall(system.setup_from_options(comm));
  PetscCall(PetscOptionsClearValue(nullptr, "-dem_material_particle_E"));
  PetscCall(PetscOptionsClearValue(nullptr, "-dem_material_wall_E"));
  parallel::Decomposition dec;
  PetscCall(test::setup_pour_box(comm, periodic_x, &dec));
  const Vec3 length = dec.length();
  const int wall = system.materials().index("wall");
  auto &walls = system.walls();
  for (int d = periodic_x ? 1 : 0; d < 3; ++d) {
    walls.push_back(dem::make_plane_wall("low", wall, Vec3::Zero(), Vec3::Unit(d)));
    walls.push_back(dem::make_plane_wall("high", wall, length, -Vec3::Unit(d)));
  }
  // 384 spheres on a jittered lattice, random velocities: the same set on every rank count.
  const double rho = system.materials().material(0).density;
  std::int64_t id = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 3; ++k, ++id) {
        std::mt19937_64 rng(17 + id);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        dem::NewBody b;
        b.id = id;
        b.diameter = 0.03 + 0.005 * u(rng);
        b.density = rho;
        b.position = Vec3(0.025 + 0.05 * i + 0.003 * u(rng), 0.025 + 0.05 * j + 0.003 * u(rng), 0.1 + 0.05 * k);
        b.velocity = 0.3 * Vec3(u(rng), u(rng), u(rng));
        if (dec.owner(b.position) == rank) PetscCall(system.particles().add_body(b));
      }
  parallel::DemExchange exchange;
  PetscCall(exchange.setup(dec));
  PetscCall(parallel::initial_rebuild(system, exchange, 0));
  parallel::connect(system, exchange);
  dem::StepLimitInfo limit;
  PetscCall(system.stable_step(&limit));
  const double dt = 0.5 * limit.dt;
  for (int s = 0; s < steps; ++s) {
    PetscCall(system.step(dt));
    const auto &B = system.particles().bodies();
    double momentum[3] = {0, 0, 0};
    for (PetscInt b = 0; b < system.particles().owned_bodies(); ++b)
      for (int d = 0; d < 3; ++d) momentum[d] += B.mass[b] * B.velocity[b][d];
    out->record(comm, momentum, system.kinetic_energy(), system.particles().owned_bodies());
  }
  out->rebuilds = exchange.stats().rebuilds;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

class ParallelDemSystem : public ::testing::TestWithParam<bool> {};

TEST_P(ParallelDemSystem, PourMatchesTheOneRankRun) {
  test::expect_matches_one_rank(pour, GetParam(), 300, 384, 2);
}

INSTANTIATE_TEST_SUITE_P(ClosedAndPeriodic, ParallelDemSystem, ::testing::Values(false, true));
