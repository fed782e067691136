// The parallel DEM step (include/talus/parallel/dem_exchange.hpp) against the one-rank run:
// a pour of spheres and 3-sphere clumps under gravity in a closed box and in a box periodic
// in x, with a spring-dashpot test contact law, a Verlet-type rebuild rule (rebuild when any
// body moved more than skin/2, else refresh the ghosts), the contact rule and reverse sums.
// Every step: the body count is conserved and the total momentum and kinetic energy match the
// one-rank run to 1e-10 relative (only the order of floating-point sums differs) over 200
// steps, which include several migrations and periodic crossings.
#include <gtest/gtest.h>

#include "parallel_pour_fixture.hpp"
#include "parallel_test_bodies.hpp"
#include "talus/parallel/dem_exchange.hpp"

using namespace talus;
using talus::test::Vec3;

namespace {

PetscErrorCode pour(MPI_Comm comm, bool periodic_x, int steps, test::PourSeries *out) {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  parallel::Decomposition dec;
  PetscCall(test::setup_pour_box(comm, periodic_x, &dec));
  dem::ParticleStore store;
  const std::int32_t rod = store.add_template(test::three_sphere_template());
  for (std::int64_t id = rank; id < 260; id += size) {
    dem::NewBody b = test::random_body(id, dec, rod);
    b.velocity *= 0.3;
    PetscCall(store.add_body(b));
  }
  const double skin = 0.01, dt = 2e-4;
  parallel::DemExchange exchange;
  PetscCall(exchange.setup(dec, skin));
  PetscCall(exchange.rebuild(store, nullptr, 0));
  std::vector<Vec3> reference(store.bodies().position.begin(), store.bodies().position.begin() + store.owned_bodies());
  auto &B = store.bodies();
  for (int k = 0; k < steps; ++k) {
    store.zero_forces();
    const auto &S = store.spheres();
    const std::span<const std::int64_t> ids(B.id);
    for (PetscInt s = 0; s < store.owned_spheres(); ++s)
      for (PetscInt t = 0; t < store.total_spheres(); ++t) {
        const PetscInt a = S.body[s], b = S.body[t];
        if ((t < store.owned_spheres() && t <= s) || B.id[a] == B.id[b] ||
            !parallel::computes_contact(a, b, store.owned_bodies(), ids))
          continue;
        const Vec3 d = S.position[t] - S.position[s];
        const double overlap = S.radius[s] + S.radius[t] - d.norm();
        if (overlap <= 0) continue;
        const Vec3 n = d / d.norm(), vrel = B.velocity[b] - B.velocity[a];
        const Vec3 f = -(3e3 * overlap + 1.0 * vrel.dot(n)) * n;
        B.force[a] += f, B.force[b] -= f;
        const Vec3 p = S.position[s] + (S.radius[s] - 0.5 * overlap) * n;
        B.torque[a] += (p - B.position[a]).cross(f), B.torque[b] += (p - B.position[b]).cross(-f);
      }
    PetscCall(exchange.reverse_sum(store));
    double momentum[3] = {0, 0, 0}, energy = 0, moved = 0;
    for (PetscInt b = 0; b < store.owned_bodies(); ++b) {
      B.velocity[b] += dt * (B.force[b] / B.mass[b] + Vec3(0, 0, -9.81));
      B.angular_momentum[b] += dt * B.torque[b];
      B.position[b] += dt * B.velocity[b];
      for (int d = periodic_x ? 1 : 0; d < 3; ++d) {  // walls: elastic reflection
        const double lo = dec.origin()[d], hi = lo + dec.length()[d];
        if (B.position[b][d] < lo) B.position[b][d] = 2 * lo - B.position[b][d], B.velocity[b][d] *= -1;
        if (B.position[b][d] > hi) B.position[b][d] = 2 * hi - B.position[b][d], B.velocity[b][d] *= -1;
      }
      for (int d = 0; d < 3; ++d) momentum[d] += B.mass[b] * B.velocity[b][d];
      energy += 0.5 * B.mass[b] * B.velocity[b].squaredNorm() + B.angular_momentum[b].squaredNorm();
      moved = std::max(moved, (B.position[b] - reference[b]).norm());
    }
    out->record(comm, momentum, energy, store.owned_bodies());
    store.update_owned_spheres();
    bool stale;
    PetscCall(exchange.any_rank(moved > 0.5 * skin, &stale));
    if (stale) {
      PetscCall(exchange.rebuild(store, nullptr, k + 1));
      reference.assign(B.position.begin(), B.position.begin() + store.owned_bodies());
    } else {
      PetscCall(exchange.refresh(store));
    }
  }
  out->rebuilds = exchange.stats().rebuilds;
  PetscFunctionReturn(PETSC_SUCCESS);
}

}  // namespace

class ParallelPour : public ::testing::TestWithParam<bool> {};

TEST_P(ParallelPour, MatchesTheOneRankRun) { test::expect_matches_one_rank(pour, GetParam(), 200, 260, 4); }

INSTANTIATE_TEST_SUITE_P(ClosedAndPeriodic, ParallelPour, ::testing::Values(false, true));
