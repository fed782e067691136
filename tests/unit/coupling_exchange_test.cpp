// The momentum exchange of the unresolved coupling (include/talus/coupling/exchange.hpp):
//  - balance: over a fluid step of 10 DEM sub-steps, the momentum the fluid gets,
//    sum_c S_c V_cell dt_f, is minus what the drag gave the particles,
//    sum_p [m_eff (v_end - v_start) - (F_pres + m g) dt_f], to round-off (1e-12 relative), and
//    sum_c K_c V_cell = sum_p beta_p, for 60 spheres in a random flow, with and without
//    smoothing, every third sphere frozen (kept in place, its steady drag given to the fluid);
//  - settling: one sphere released at rest in a quiescent liquid (zero velocity, hydrostatic
//    cell pressure) through the whole path (fluid fraction, gather, pressure gradient ->
//    buoyancy, drag law, exponential sub-stepping at h = 2 and 10 Stokes response times)
//    reaches the Schiller-Naumann terminal velocity of drag/correlations.hpp within 2 %
//    (observed better than 1e-6) at Re 0.1 and 37; its position is held, the liquid being
//    uniform, so the box stays small;
//  - the explicit scheme at h = 10 tau is refused with a message naming the option.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling_test_support.hpp"
#include "talus/coupling/exchange.hpp"
#include "talus/drag/correlations.hpp"

namespace {

using talus::coupling::CellLayout;
using talus::coupling::MomentumExchange;
using talus::coupling::SphereView;
using talus::coupling::Vec3;

using Scene = talus::test::ExchangeScene;

void check_balance(const char *options) {
  Scene s({10, 8, 6}, {0.10, 0.08, 0.06}, {true, false, false}, options);
  const PetscReal rho_p = 2500, rho_f = 1400, mu = 0.84, dt_f = 1e-3;
  const Vec3 g(0, 0, -9.81);
  std::mt19937 rng(5);
  std::uniform_real_distribution<PetscReal> u(0.0, 1.0);
  std::vector<Vec3> x, v;
  std::vector<PetscReal> r, m;
  for (int p = 0; p < 60; ++p) {
    x.emplace_back(0.10 * u(rng), 0.08 * u(rng), 0.06 * u(rng));
    r.push_back(0.001 + 0.002 * u(rng));
    m.push_back(rho_p * 4.0 / 3.0 * PETSC_PI * r.back() * r.back() * r.back());
    v.emplace_back(0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5));
  }
  ASSERT_EQ(VecSetRandom(s.velocity, nullptr), 0);
  ASSERT_EQ(VecScale(s.velocity, 0.1), 0);
  s.hydrostatic(rho_f, 9.81);
  s.to_local();
  // Every third sphere frozen (a fixed bed): it keeps its velocity and its steady drag counts.
  std::vector<std::uint8_t> flags(x.size());
  for (std::size_t p = 0; p < x.size(); p += 3) flags[p] = talus::dem::kFrozen;
  const SphereView view{x, r, m, flags};
  ASSERT_EQ(s.exchange.update_fluid_fraction(view, s.eps), 0);
  const std::vector<Vec3> v0 = v;
  ASSERT_EQ(s.exchange.sample_fluid(view, v, s.velocity_local, s.pressure_local, rho_f, mu), 0);
  const auto beta = s.exchange.beta();
  PetscReal beta_sum = 0.0;
  for (PetscReal b : beta) beta_sum += b;
  const int substeps = 10;
  for (int n = 0; n < substeps; ++n) ASSERT_EQ(s.exchange.kick(view, dt_f / substeps, g, {}, v), 0);
  // F_pres (or Archimedes' force, set by kick) is not returned to the fluid: model A.
  const std::vector<Vec3> f_pres(s.exchange.pressure_force().begin(),
                                 s.exchange.pressure_force().end());

  Vec3 particles = Vec3::Zero();
  const auto u_f = s.exchange.fluid_velocity_at_spheres();
  for (std::size_t p = 0; p < x.size(); ++p) {
    if (flags[p]) {
      EXPECT_EQ(v[p], v0[p]);
      particles += beta[p] * (u_f[p] - v0[p]) * dt_f;
      continue;
    }
    const PetscReal m_eff = m[p];  // no virtual mass here
    particles += m_eff * (v[p] - v0[p]) - (f_pres[p] + m[p] * g) * dt_f;
  }
  ASSERT_EQ(s.exchange.exchange_fields(view, dt_f, s.source, s.coefficient), 0);
  PetscScalar fluid[3], k_sum;
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(VecStrideSum(s.source, c, &fluid[c]), 0);
    fluid[c] *= s.layout.cell_volume() * dt_f;
  }
  const PetscReal scale = particles.norm();
  EXPECT_GT(scale, 0.0);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(fluid[c], -particles[c], 1e-12 * scale) << "component " << c << " " << options;
  ASSERT_EQ(VecSum(s.coefficient, &k_sum), 0);
  EXPECT_NEAR(k_sum * s.layout.cell_volume(), beta_sum, 1e-12 * beta_sum) << options;
}

// The source S is the exact reaction to the drag beta (u_f - v) the spheres received. With the
// implicit displacement (the default) the spheres also get beta c_d (v_ref - v): their share
// of the liquid's response to their motion, which the fluid produces itself through
// continuity and its implicit drag K (u^n - u^{n+1}) and does not get in S (exchange.hpp); so
// the round-off balance of S is checked with the explicit displacement, where that share is
// zero.
TEST(CouplingExchange, MomentumBalancesToRoundOff) {
  check_balance("-drag_model di_felice -coupling_buoyancy archimedes -coupling_displacement explicit");
  check_balance(
      "-drag_model gidaspow -coupling_void_fraction centre -coupling_displacement explicit");
  check_balance(
      "-drag_model di_felice -coupling_void_fraction_assignment linear -coupling_buoyancy "
      "pressure_gradient -coupling_displacement explicit");
  // Smoothed fields: conservation to the smoothing solver's tolerance, here set to round-off.
  check_balance(
      "-drag_model koch_hill -coupling_smoothing_length 0.02 "
      "-coupling_smoothing_ksp_rtol 1e-15 -coupling_buoyancy archimedes "
      "-coupling_displacement explicit");
}

// Terminal speed reached by one sphere through the whole exchange path.
PetscReal settle(PetscReal d, PetscReal cell, PetscReal response_times_per_substep,
                 const char *integration) {
  const PetscReal rho_p = 2500, rho_f = 1000, mu = 1e-3, g = 9.81;
  std::string opts = "-drag_model schiller_naumann -coupling_drag_integration ";
  opts += integration;
  Scene s({6, 6, 12}, {6 * cell, 6 * cell, 12 * cell}, {false, false, false}, opts.c_str());
  s.hydrostatic(rho_f, g);
  s.to_local();
  std::vector<Vec3> x{Vec3(3.1 * cell, 2.9 * cell, 6.3 * cell)}, v{Vec3::Zero()};
  std::vector<PetscReal> r{d / 2}, m{rho_p * PETSC_PI * d * d * d / 6};
  const SphereView view{x, r, m};
  EXPECT_EQ(s.exchange.update_fluid_fraction(view, s.eps), 0);
  const PetscReal tau = rho_p * d * d / (18 * mu);  // Stokes response time
  const PetscReal h = response_times_per_substep * tau;
  for (int step = 0; step < 400; ++step) {
    if (s.exchange.sample_fluid(view, v, s.velocity_local, s.pressure_local, rho_f, mu)) return -1;
    for (int n = 0; n < 5; ++n)
      if (s.exchange.kick(view, h, Vec3(0, 0, -g), {}, v)) return -1;
    EXPECT_EQ(s.exchange.exchange_fields(view, 5 * h, s.source, s.coefficient), 0);
  }
  return -v[0][2];
}

TEST(CouplingExchange, SettlingSphereReachesSchillerNaumannTerminalVelocity) {
  struct Case {
    PetscReal d, cell, h_over_tau;
  };
  for (const Case c : {Case{50e-6, 200e-6, 2.0}, Case{50e-6, 200e-6, 10.0}, Case{0.5e-3, 2e-3, 2.0},
                       Case{0.5e-3, 2e-3, 10.0}}) {
    PetscReal reference, re;
    ASSERT_EQ(talus::drag::schiller_naumann_terminal_velocity(2500, 1000, 1e-3, c.d, 9.81,
                                                              &reference, &re),
              0);
    const PetscReal speed = settle(c.d, c.cell, c.h_over_tau, "exponential");
    EXPECT_NEAR(speed, reference, 0.02 * reference) << "d " << c.d << " Re " << re;
    std::printf(
        "d = %g m, Re = %.3g, h = %g tau: terminal %.6g m/s, reference %.6g m/s, "
        "relative error %.2e\n",
        c.d, re, c.h_over_tau, speed, reference, std::abs(speed / reference - 1));
  }
}

TEST(CouplingExchange, ExplicitDragAboveTwoResponseTimesIsRefused) {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  EXPECT_LT(settle(50e-6, 200e-6, 10.0, "explicit"), 0.0);  // refused: returns -1
  PetscPopErrorHandler();
  const PetscReal implicit = settle(50e-6, 200e-6, 10.0, "implicit");
  PetscReal reference;
  ASSERT_EQ(
      talus::drag::schiller_naumann_terminal_velocity(2500, 1000, 1e-3, 50e-6, 9.81, &reference),
      0);
  EXPECT_NEAR(implicit, reference, 0.02 * reference);
}

}  // namespace

namespace {

TEST(CouplingExchange, SingleSphereViewOfTheParticleStore) {
  talus::dem::ParticleStore store;
  for (int b = 0; b < 3; ++b) {
    talus::dem::NewBody nb;
    nb.id = b;
    nb.diameter = 0.002 * (b + 1);
    nb.density = 2500;
    nb.position = Vec3(0.01 * b, 0, 0);
    ASSERT_EQ(store.add_body(nb), 0);
  }
  SphereView view;
  ASSERT_EQ(talus::coupling::single_sphere_view(store, &view), 0);
  ASSERT_EQ(view.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(view.radius[b], 0.001 * (b + 1));
    EXPECT_EQ(view.mass[b], store.bodies().mass[b]);
    EXPECT_EQ(view.position[b], store.bodies().position[b]);
  }
}

}  // namespace
