// The DEM system's velocity-kick hook (DemSystem::set_velocity_kick), through which the coupling
// integrates gravity, contact and fluid forces together:
//  - a hook that does exactly v += h (F (1/m) + g), 1/m the store's (inverse_masses),
//    reproduces plain velocity Verlet bit for bit for spheres colliding with each other and the
//    walls of a box (the hook sits where the translational half-kicks were, the torque kick is
//    unchanged, gravity is applied once);
//  - with MomentumExchange::kick as the hook, one sphere released at rest in a quiescent liquid
//    (hydrostatic pressure: buoyancy through the pressure-gradient force) reaches the
//    Schiller-Naumann terminal velocity (drag/correlations.hpp) within 2 %
//    (observed 6e-7); gravity applied twice would nearly double the speed.
#include <gtest/gtest.h>

#include <random>

#include "coupling_test_support.hpp"
#include "dem_test_support.hpp"
#include "talus/coupling/exchange.hpp"
#include "talus/dem/integrator.hpp"
#include "talus/drag/correlations.hpp"

namespace {

using talus::coupling::Vec3;
namespace dem = talus::dem;

const std::vector<std::string> kSoftGlass = {
    "-dem_materials particle,wall",     "-dem_material_particle_E 1e7",
    "-dem_material_particle_nu 0.25",   "-dem_material_particle_rho 2500",
    "-dem_material_wall_rigid",         "-dem_contact_model hertz_mindlin",
    "-dem_restitution 0.5",             "-dem_friction 0.4"};

void bouncing_spheres(dem::DemSystem *system, bool hook) {
  ASSERT_EQ(dem::test::setup_system(system, kSoftGlass), 0);
  auto &walls = system->walls();
  for (int d = 0; d < 3; ++d) {
    walls.push_back(dem::make_plane_wall("low", 1, Vec3::Zero(), Vec3::Unit(d)));
    walls.push_back(dem::make_plane_wall("high", 1, Vec3::Constant(0.1), -Vec3::Unit(d)));
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 27; ++i) {
    dem::NewBody b;
    b.id = i;
    b.diameter = 0.015;
    b.density = 2500;
    b.position = Vec3(0.02 + 0.03 * (i % 3), 0.02 + 0.03 * (i / 3 % 3), 0.02 + 0.03 * (i / 9));
    b.velocity = 0.5 * Vec3(u(rng), u(rng), u(rng));
    ASSERT_EQ(system->particles().add_body(b), 0);
  }
  if (hook)
    system->set_velocity_kick([system](PetscReal h) -> PetscErrorCode {
      auto &b = system->particles().bodies();
      const PetscReal *inverse_mass = system->particles().inverse_masses();
      for (PetscInt i = 0; i < system->particles().owned_bodies(); ++i)
        b.velocity[i] += h * (b.force[i] * inverse_mass[i] + system->gravity());
      return PETSC_SUCCESS;
    });
}

TEST(CouplingDemKick, PlainKickHookReproducesVelocityVerlet) {
  dem::DemSystem plain, hooked;
  bouncing_spheres(&plain, false);
  bouncing_spheres(&hooked, true);
  // Contacts summed over the steps: whether any is open at the last step is chance.
  long contacts = 0;
  for (int s = 0; s < 3000; ++s) {
    ASSERT_EQ(plain.step(2e-5), 0);
    ASSERT_EQ(hooked.step(2e-5), 0);
    contacts += plain.contact_stats().sphere_contacts + plain.contact_stats().wall_contacts;
  }
  EXPECT_GT(contacts, 0);
  const auto &a = plain.particles().bodies(), &b = hooked.particles().bodies();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position[i], b.position[i]) << i;
    EXPECT_EQ(a.velocity[i], b.velocity[i]) << i;
    EXPECT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << i;
  }
}

TEST(CouplingDemKick, SettlingThroughTheExchangeKickReachesTerminalVelocity) {
  // Glass (2500) in a viscous liquid: d = 2 mm, mu = 0.1 Pa s, Re ~ 0.6, tau = 5.6 ms.
  const PetscReal rho_p = 2500, rho_f = 1000, mu = 0.1, d = 2e-3, g = 9.81;
  PetscOptionsInsertString(nullptr, "-drag_model schiller_naumann");
  DM dm;
  talus::coupling::CellLayout layout;
  ASSERT_EQ(talus::test::make_cell_grid(PETSC_COMM_SELF, {4, 4, 16}, {0.016, 0.016, 0.064},
                                        {false, false, false}, &dm, &layout),
            0);
  talus::coupling::MomentumExchange exchange;
  ASSERT_EQ(exchange.set_from_options(PETSC_COMM_SELF), 0);
  ASSERT_EQ(exchange.setup(layout), 0);
  PetscOptionsClearValue(nullptr, "-drag_model");
  Vec eps, pressure, pressure_local, velocity_local, source, coefficient;
  DMCreateGlobalVector(dm, &eps);
  DMCreateGlobalVector(dm, &pressure);
  DMCreateGlobalVector(dm, &coefficient);
  DMCreateLocalVector(dm, &pressure_local);
  DMCreateLocalVector(exchange.vector_dm(), &velocity_local);
  DMCreateGlobalVector(exchange.vector_dm(), &source);
  VecZeroEntries(velocity_local);
  PetscScalar ***p;
  DMDAVecGetArray(dm, pressure, &p);
  for (PetscInt k = 0; k < 16; ++k)
    for (PetscInt j = 0; j < 4; ++j)
      for (PetscInt i = 0; i < 4; ++i) p[k][j][i] = rho_f * g * (0.064 - layout.centre(2, k));
  DMDAVecRestoreArray(dm, pressure, &p);
  DMGlobalToLocal(dm, pressure, INSERT_VALUES, pressure_local);

  dem::DemSystem system;
  ASSERT_EQ(dem::test::setup_system(&system, {"-dem_material_particle_E 1e8",
                                              "-dem_gravity 0,0,-9.81"}),
            0);
  dem::NewBody b;
  b.diameter = d;
  b.density = rho_p;
  b.position = Vec3(0.008, 0.008, 0.050);
  ASSERT_EQ(system.particles().add_body(b), 0);
  auto &store = system.particles();
  talus::coupling::SphereView view;
  auto velocities = [&] {
    return std::span<Vec3>(store.bodies().velocity.data(), store.owned_bodies());
  };
  system.set_velocity_kick([&](PetscReal h) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(talus::coupling::single_sphere_view(store, &view));
    PetscCall(exchange.kick(view, h, system.gravity(),
                            std::span<const Vec3>(store.bodies().force.data(), view.size()),
                            velocities()));
    PetscFunctionReturn(PETSC_SUCCESS);
  });
  dem::StepLimitInfo limit;
  ASSERT_EQ(system.stable_step(&limit), 0);
  const PetscReal tau = rho_p * d * d / (18 * mu), dt_fluid = 0.2 * tau;
  const int substeps = static_cast<int>(std::ceil(dt_fluid / limit.dt));
  for (PetscReal t = 0; t < 12 * tau; t += dt_fluid) {
    ASSERT_EQ(talus::coupling::single_sphere_view(store, &view), 0);
    ASSERT_EQ(exchange.update_fluid_fraction(view, eps), 0);
    ASSERT_EQ(exchange.sample_fluid(view, velocities(), velocity_local, pressure_local, rho_f, mu),
              0);
    for (int n = 0; n < substeps; ++n) ASSERT_EQ(system.step(dt_fluid / substeps), 0);
    ASSERT_EQ(exchange.exchange_fields(view, dt_fluid, source, coefficient), 0);
  }
  PetscReal reference, re;
  ASSERT_EQ(talus::drag::schiller_naumann_terminal_velocity(rho_p, rho_f, mu, d, g, &reference, &re),
            0);
  const PetscReal speed = -store.bodies().velocity[0].z();
  EXPECT_NEAR(speed, reference, 0.02 * reference);
  std::printf("DemSystem + exchange kick: Re %.3g, terminal %.6g m/s, Schiller-Naumann %.6g m/s, "
              "relative error %.2e\n",
              re, speed, reference, std::abs(speed / reference - 1));
  for (Vec *v : {&eps, &pressure, &pressure_local, &velocity_local, &source, &coefficient})
    VecDestroy(v);
  DMDestroy(&dm);
}

}  // namespace
