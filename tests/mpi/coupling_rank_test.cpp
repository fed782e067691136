// Rank invariance of the fluid volume fraction (include/talus/coupling/void_fraction.hpp): the
// field computed on N ranks, each depositing only the spheres whose centre lies in its
// subdomain, equals the field computed on one rank from all spheres, cell by cell, to round-off
// (the only difference is the order of a sum), also after smoothing (to the solver tolerance). Run
// at 1, 2, 3 and 4 ranks by ctest (mpi.npN).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling_test_support.hpp"
#include "talus/coupling/body_spheres.hpp"
#include "talus/coupling/exchange.hpp"
#include "talus/coupling/smoothing.hpp"
#include "talus/coupling/void_fraction.hpp"

namespace {

using talus::coupling::CellLayout;
using talus::coupling::ParticleKernel;
using talus::coupling::Vec3;
using talus::coupling::VoidFractionMethod;

void solid_fraction_on(MPI_Comm comm, const ParticleKernel &kernel,
                       const std::vector<Vec3> &centres, const std::vector<PetscReal> &radii,
                       bool keep_owned_only, PetscReal smoothing_length, DM *dm, Vec *natural) {
  CellLayout layout;
  ASSERT_EQ(talus::test::make_cell_grid(comm, {12, 10, 8}, {0.12, 0.10, 0.08}, {true, false, false},
                                        dm, &layout),
            0);
  std::vector<Vec3> mine;
  std::vector<PetscReal> mine_r;
  for (std::size_t p = 0; p < centres.size(); ++p)
    if (!keep_owned_only || layout.owns_point(centres[p])) {
      mine.push_back(centres[p]);
      mine_r.push_back(radii[p]);
    }
  Vec local, global;
  ASSERT_EQ(DMCreateLocalVector(*dm, &local), 0);
  ASSERT_EQ(DMCreateGlobalVector(*dm, &global), 0);
  ASSERT_EQ(kernel.solid_fraction(layout, mine, mine_r, local, global), 0);
  talus::coupling::Smoother smoother;
  smoother.set_length(smoothing_length);
  ASSERT_EQ(smoother.setup(layout), 0);
  ASSERT_EQ(smoother.smooth(global), 0);
  ASSERT_EQ(DMDACreateNaturalVector(*dm, natural), 0);
  ASSERT_EQ(DMDAGlobalToNaturalBegin(*dm, global, INSERT_VALUES, *natural), 0);
  ASSERT_EQ(DMDAGlobalToNaturalEnd(*dm, global, INSERT_VALUES, *natural), 0);
  VecDestroy(&local);
  VecDestroy(&global);
}

void check_rank_invariance(VoidFractionMethod method, PetscReal smoothing_length,
                           PetscReal tolerance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<PetscReal> u(0.0, 1.0);
  std::vector<Vec3> centres;
  std::vector<PetscReal> radii;
  for (int p = 0; p < 400; ++p) {
    centres.emplace_back(0.12 * u(rng), 0.10 * u(rng), 0.08 * u(rng));
    radii.push_back(0.002 + 0.008 * u(rng));  // up to 0.8 cell: many straddle rank boundaries
  }
  ParticleKernel kernel;
  kernel.configure(method, 2, 4);

  DM dm_par, dm_ser = nullptr;
  Vec nat_par, nat_ser = nullptr;
  solid_fraction_on(PETSC_COMM_WORLD, kernel, centres, radii, true, smoothing_length, &dm_par,
                    &nat_par);
  // Gather the distributed field on rank 0, in natural order.
  VecScatter to_zero;
  Vec on_zero;
  ASSERT_EQ(VecScatterCreateToZero(nat_par, &to_zero, &on_zero), 0);
  ASSERT_EQ(VecScatterBegin(to_zero, nat_par, on_zero, INSERT_VALUES, SCATTER_FORWARD), 0);
  ASSERT_EQ(VecScatterEnd(to_zero, nat_par, on_zero, INSERT_VALUES, SCATTER_FORWARD), 0);

  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    solid_fraction_on(PETSC_COMM_SELF, kernel, centres, radii, false, smoothing_length, &dm_ser,
                      &nat_ser);
    Vec diff;
    ASSERT_EQ(VecDuplicate(nat_ser, &diff), 0);
    ASSERT_EQ(VecWAXPY(diff, -1.0, on_zero, nat_ser), 0);
    PetscReal worst, largest;
    ASSERT_EQ(VecNorm(diff, NORM_INFINITY, &worst), 0);
    ASSERT_EQ(VecNorm(nat_ser, NORM_INFINITY, &largest), 0);
    EXPECT_GT(largest, 0.05);
    EXPECT_LE(worst, tolerance) << "largest solid fraction " << largest;
    VecDestroy(&diff);
    VecDestroy(&nat_ser);
    DMDestroy(&dm_ser);
  }
  VecScatterDestroy(&to_zero);
  VecDestroy(&on_zero);
  VecDestroy(&nat_par);
  DMDestroy(&dm_par);
}

TEST(CouplingRankInvariance, DividedSolidFraction) {
  check_rank_invariance(VoidFractionMethod::divided, 0.0, 1e-14);
}
// Smoothed over 2 cells: the same to the smoothing solver's tolerance (rtol 1e-12).
TEST(CouplingRankInvariance, SmoothedSolidFraction) {
  check_rank_invariance(VoidFractionMethod::divided, 0.02, 1e-10);
}
TEST(CouplingRankInvariance, CentreSolidFraction) {
  check_rank_invariance(VoidFractionMethod::centre, 0.0, 1e-14);
}

}  // namespace

// The momentum exchange in parallel: each rank samples, kicks and deposits its owned spheres;
// the momentum source field equals the one-rank field (natural order, to round-off) and its
// total balances the particles' drag impulse summed over ranks (1e-12 relative), with the
// explicit displacement (with the implicit one the particles' displacement share is the fluid's
// own K term, not S: tests/unit/coupling_exchange_test.cpp, MomentumBalancesToRoundOff); also
// with clumps (half the bodies two-sphere clumps, spinning, kicked by kick_bodies).
namespace exchange_test {

using talus::coupling::MomentumExchange;
using talus::coupling::SphereView;

struct Result {
  Vec source_natural = nullptr;
  DM dm = nullptr;
  PetscReal fluid[3] = {0, 0, 0}, particles[3] = {0, 0, 0};
};

// The bodies: single spheres, or (clumps) a mix of spheres and two-sphere clumps whose spheres
// reach across rank boundaries, each body on the rank owning its centre.
void run(MPI_Comm comm, bool keep_owned_only, bool clumps, Result *res) {
  PetscOptionsInsertString(nullptr,
                           "-drag_model di_felice -coupling_smoothing_length 0.015 "
                           "-coupling_smoothing_ksp_rtol 1e-14 -coupling_buoyancy archimedes "
                           "-coupling_displacement explicit");
  CellLayout layout;
  ASSERT_EQ(talus::test::make_cell_grid(comm, {12, 10, 8}, {0.12, 0.10, 0.08}, {true, false, false},
                                        &res->dm, &layout),
            0);
  MomentumExchange ex;
  ASSERT_EQ(ex.set_from_options(comm), 0);
  ASSERT_EQ(ex.setup(layout), 0);
  PetscOptionsClear(nullptr);
  // Spheres, the same list on every rank; each keeps those whose centre it owns.
  std::mt19937 rng(3);
  std::uniform_real_distribution<PetscReal> u(0.0, 1.0);
  std::vector<Vec3> x, v;
  std::vector<PetscReal> r, m;
  std::vector<int> index;  // in the list of all ranks: what a body's shape and spin follow
  for (int p = 0; p < 300; ++p) {
    const Vec3 c(0.12 * u(rng), 0.10 * u(rng), 0.08 * u(rng));
    const PetscReal radius = 0.001 + 0.004 * u(rng);
    const Vec3 vel(0.02 * u(rng), 0.0, -0.01 * u(rng));
    if (keep_owned_only && !layout.owns_point(c)) continue;
    x.push_back(c), r.push_back(radius), v.push_back(vel), index.push_back(p);
    m.push_back(2500 * 4.0 / 3.0 * PETSC_PI * radius * radius * radius);
  }
  // A smooth analytic fluid velocity and a hydrostatic pressure, the same whatever the layout.
  Vec vel, vel_local, p, p_local, eps, source, coefficient;
  DMCreateGlobalVector(ex.vector_dm(), &vel);
  DMCreateLocalVector(ex.vector_dm(), &vel_local);
  DMCreateGlobalVector(ex.vector_dm(), &source);
  DMCreateGlobalVector(res->dm, &p);
  DMCreateLocalVector(res->dm, &p_local);
  DMCreateGlobalVector(res->dm, &eps);
  DMCreateGlobalVector(res->dm, &coefficient);
  PetscScalar ****va, ***pa;
  DMDAVecGetArrayDOF(ex.vector_dm(), vel, &va);
  DMDAVecGetArray(res->dm, p, &pa);
  for (PetscInt k = layout.owned_start[2]; k < layout.owned_start[2] + layout.owned_size[2]; ++k)
    for (PetscInt j = layout.owned_start[1]; j < layout.owned_start[1] + layout.owned_size[1]; ++j)
      for (PetscInt i = layout.owned_start[0]; i < layout.owned_start[0] + layout.owned_size[0];
           ++i) {
        const PetscReal cx = layout.centre(0, i), cy = layout.centre(1, j),
                        cz = layout.centre(2, k);
        va[k][j][i][0] = 0.05 * std::sin(2 * PETSC_PI * cx / 0.12) + cz;
        va[k][j][i][1] = 0.01 * cy;
        va[k][j][i][2] = -0.02 * cx * cz;
        pa[k][j][i] = 1400 * 9.81 * (0.08 - cz);
      }
  DMDAVecRestoreArrayDOF(ex.vector_dm(), vel, &va);
  DMDAVecRestoreArray(res->dm, p, &pa);
  DMGlobalToLocal(ex.vector_dm(), vel, INSERT_VALUES, vel_local);
  DMGlobalToLocal(res->dm, p, INSERT_VALUES, p_local);

  SphereView view{x, r, m};
  const PetscReal dt_f = 2e-3;
  const Vec3 g(0, 0, -9.81);
  talus::dem::ParticleStore store;
  talus::coupling::BodySpheres body_spheres;
  if (clumps) {
    talus::dem::BodyTemplate pair;  // two touching spheres of diameter 1/2^(1/3), on x
    const PetscReal a = 0.5 / std::cbrt(2.0);
    pair.name = "pair";
    pair.sphere_offsets = {Vec3(-a, 0, 0), Vec3(a, 0, 0)};
    pair.sphere_radii = {a, a};
    pair.unit_volume = PETSC_PI / 6;
    const PetscReal m_s = PETSC_PI / 12;
    pair.unit_principal_moments = Vec3(0.8 * m_s * a * a, 2.8 * m_s * a * a, 2.8 * m_s * a * a);
    const std::int32_t t = store.add_template(pair);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const int q = index[k];
      talus::dem::NewBody nb;
      nb.id = static_cast<std::int64_t>(q);
      nb.template_index = q % 2 ? t : 0;
      nb.diameter = 2 * r[k];
      nb.density = 2500;
      nb.position = x[k];
      nb.velocity = v[k];
      nb.orientation =
          talus::dem::Quat(1.0, 0.3 * (q % 5), 0.2 * (q % 3), 0.1 * (q % 7)).normalized();
      nb.angular_velocity = Vec3(5.0 * (q % 3), -3.0, 2.0 * (q % 4));
      ASSERT_EQ(store.add_body(nb), 0);
    }
    ASSERT_EQ(body_spheres.view(store, &view), 0);
  }
  ASSERT_EQ(ex.update_fluid_fraction(view, eps), 0);
  auto &bodies = store.bodies();
  const std::span<Vec3> velocity = clumps ? std::span<Vec3>(bodies.velocity) : std::span<Vec3>(v);
  ASSERT_EQ(ex.sample_fluid(view, clumps ? body_spheres.velocities(store) : v, vel_local, p_local,
                            1400, 0.84),
            0);
  const std::vector<Vec3> v0(velocity.begin(), velocity.end());
  for (int n = 0; n < 8; ++n)
    ASSERT_EQ(clumps ? ex.kick_bodies(view, bodies, store.owned_bodies(), dt_f / 8, g)
                     : ex.kick(view, dt_f / 8, g, {}, v),
              0);
  // Archimedes' force (set by kick; not returned to the fluid), summed over each body's spheres.
  const auto f_pres = ex.pressure_force();
  PetscReal local[3] = {0, 0, 0};
  for (std::size_t q = 0; q < velocity.size(); ++q) {
    const PetscInt first = clumps ? bodies.first_sphere[q] : static_cast<PetscInt>(q);
    const PetscInt last = clumps ? first + bodies.sphere_count[q] : first + 1;
    Vec3 pressure = Vec3::Zero();
    for (PetscInt s = first; s < last; ++s) pressure += f_pres[s];
    const PetscReal mass = clumps ? bodies.mass[q] : m[q];
    const Vec3 drag = mass * (velocity[q] - v0[q]) - (pressure + mass * g) * dt_f;
    for (int c = 0; c < 3; ++c) local[c] += drag[c];
  }
  MPI_Allreduce(local, res->particles, 3, MPIU_REAL, MPI_SUM, comm);
  ASSERT_EQ(ex.exchange_fields(view, dt_f, source, coefficient), 0);
  for (int c = 0; c < 3; ++c) {
    PetscScalar s;
    VecStrideSum(source, c, &s);
    res->fluid[c] = s * layout.cell_volume() * dt_f;
  }
  DMDACreateNaturalVector(ex.vector_dm(), &res->source_natural);
  DMDAGlobalToNaturalBegin(ex.vector_dm(), source, INSERT_VALUES, res->source_natural);
  DMDAGlobalToNaturalEnd(ex.vector_dm(), source, INSERT_VALUES, res->source_natural);
  for (Vec *w : {&vel, &vel_local, &p, &p_local, &eps, &source, &coefficient}) VecDestroy(w);
}

void check_rank_invariance(bool clumps) {
  Result par;
  run(PETSC_COMM_WORLD, true, clumps, &par);
  const PetscReal scale = std::hypot(par.particles[0], par.particles[1], par.particles[2]);
  ASSERT_GT(scale, 0.0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(par.fluid[c], -par.particles[c], 1e-12 * scale) << c;
  VecScatter to_zero;
  Vec on_zero;
  ASSERT_EQ(VecScatterCreateToZero(par.source_natural, &to_zero, &on_zero), 0);
  ASSERT_EQ(VecScatterBegin(to_zero, par.source_natural, on_zero, INSERT_VALUES, SCATTER_FORWARD),
            0);
  ASSERT_EQ(VecScatterEnd(to_zero, par.source_natural, on_zero, INSERT_VALUES, SCATTER_FORWARD), 0);
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    Result ser;
    run(PETSC_COMM_SELF, false, clumps, &ser);
    PetscReal largest, worst;
    VecNorm(ser.source_natural, NORM_INFINITY, &largest);
    VecAXPY(ser.source_natural, -1.0, on_zero);
    VecNorm(ser.source_natural, NORM_INFINITY, &worst);
    EXPECT_GT(largest, 0.0);
    EXPECT_LE(worst, 1e-11 * largest);
    VecDestroy(&ser.source_natural);
    DMDestroy(&ser.dm);
  }
  VecScatterDestroy(&to_zero);
  VecDestroy(&on_zero);
  VecDestroy(&par.source_natural);
  DMDestroy(&par.dm);
}

TEST(CouplingParallelExchange, SourceIsRankInvariantAndBalances) { check_rank_invariance(false); }
// Clumps: every fluid force of a body whose spheres reach into other ranks' cells is computed
// and returned once, by its owner (coupling/body_spheres.hpp).
TEST(CouplingParallelExchange, ClumpSourceIsRankInvariantAndBalances) {
  check_rank_invariance(true);
}

}  // namespace exchange_test
