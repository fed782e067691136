// Momentum balance of the exchange for every combination it offers (include/talus/coupling/
// exchange.hpp): -coupling_buoyancy pressure_gradient|archimedes|none x
// -coupling_drag_integration explicit|implicit|exponential x -coupling_displacement
// implicit|explicit, and (EveryFluidDrag, with smoothing over 2 cells) -coupling_fluid_drag
// reaction|reaction_local|implicit|reaction_iterated (the last's S is reaction_local's; its
// correction, summing to zero, is tested in coupling_iterated_drag_test.cpp). Over one fluid step of 10 DEM sub-steps, 60 spheres (every third frozen)
// in a random flow with hydrostatic pressure:
//     fluid loses  -sum_c S_c V_c dt_f
//   = particles gain  sum_p [m_eff (v_end - v_start) - (F_pres + m g) dt_f]
//                     - sum_p sum_h h beta_p c_p (v_ref,p - v_mean,p),
// to 1e-12 relative. The last term is zero with the explicit displacement; with the implicit one
// it is the particles' share of the liquid's own response to their motion, c = phi/eps
// (+ phi/eps^2 with -V grad p), which the fluid produces through continuity and its implicit K
// term and so does not receive in S. It is computed here from the published form of the
// update, not read from the exchange: v_ref = v at sampling (the view carries no ids), phi and
// eps at the sphere, and each sub-step's mean velocity v_mean = u_eff - F / beta_eff with
// beta_eff = beta (1 + c), u_eff = (u_f + c v_ref) / (1 + c) and F = m_eff dv / h - F_pres - m g
// the drag that sub-step gave. Frozen spheres keep their velocity and count their steady drag.
// The fluid-drag modes differ in what else S carries (the implicit mode's lumping term, whose
// cell sum is zero) and in the smoothing, which conserves to its solver's tolerance (CG, rtol
// 1e-12); measured: at most 1.3e-14 relative in every mode.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>

#include "coupling_test_support.hpp"

namespace {

using talus::coupling::SphereView;
using talus::coupling::Vec3;

// buoyancy, drag integration, displacement, fluid drag ("" = the default reaction, unsmoothed).
using Combination = std::tuple<const char *, const char *, const char *, const char *>;

class CouplingBalance : public ::testing::TestWithParam<Combination> {};

TEST_P(CouplingBalance, FluidLossEqualsParticleGain) {
  const auto [buoyancy, integration, displacement, fluid_drag] = GetParam();
  const bool smoothed = *fluid_drag != '\0';
  // Round-off.
  const std::string options =
      std::string("-drag_model di_felice -coupling_buoyancy ") + buoyancy +
      " -coupling_drag_integration " + integration + " -coupling_displacement " + displacement +
      " -coupling_virtual_mass_coefficient 0.5" +
      (smoothed ? std::string(" -coupling_smoothing_length 0.02 -coupling_fluid_drag ") + fluid_drag
                : std::string());
  const PetscReal tolerance = 1e-12;
  talus::test::ExchangeScene s({10, 8, 6}, {0.10, 0.08, 0.06}, {true, false, false},
                               options.c_str());
  // A viscous liquid (response times ~3 ms) so that the explicit scheme takes h = 0.1 ms.
  const PetscReal rho_p = 2500, rho_f = 1400, mu = 0.84, dt_f = 1e-3, h = dt_f / 10;
  const Vec3 g(0, 0, -9.81);
  std::mt19937 rng(17);
  std::uniform_real_distribution<PetscReal> u(0.0, 1.0);
  std::vector<Vec3> x, v;
  std::vector<PetscReal> r, m;
  std::vector<std::uint8_t> flags;
  for (int p = 0; p < 60; ++p) {
    x.emplace_back(0.10 * u(rng), 0.08 * u(rng), 0.06 * u(rng));
    r.push_back(0.001 + 0.003 * u(rng));
    m.push_back(rho_p * 4.0 / 3.0 * PETSC_PI * r.back() * r.back() * r.back());
    v.emplace_back(0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5));
    flags.push_back(p % 3 == 0 ? talus::dem::kFrozen : 0);
  }
  ASSERT_EQ(VecSetRandom(s.velocity, nullptr), 0);
  ASSERT_EQ(VecScale(s.velocity, 0.1), 0);
  s.hydrostatic(rho_f, 9.81);
  s.to_local();
  const SphereView view{x, r, m, flags};
  ASSERT_EQ(s.exchange.update_fluid_fraction(view, s.eps), 0);
  ASSERT_EQ(s.exchange.sample_fluid(view, v, s.velocity_local, s.pressure_local, rho_f, mu), 0);
  const std::vector<Vec3> v_ref = v;
  const auto beta = s.exchange.beta();
  const auto eps = s.exchange.fluid_fraction_at_spheres();
  const auto u_f = s.exchange.fluid_velocity_at_spheres();
  const bool implicit = std::string(displacement) == "implicit";
  const bool pressure = std::string(buoyancy) == "pressure_gradient";
  const PetscReal c_vm = 0.5;

  Vec3 gain = Vec3::Zero(), share = Vec3::Zero();
  for (int n = 0; n < 10; ++n) {
    const std::vector<Vec3> start = v;
    ASSERT_EQ(s.exchange.kick(view, h, g, {}, v), 0);
    const auto f_pres = s.exchange.pressure_force();  // Archimedes' is set by the kick
    for (std::size_t p = 0; p < x.size(); ++p) {
      if (flags[p]) {
        EXPECT_EQ(v[p], start[p]);
        gain += h * beta[p] * (u_f[p] - start[p]);
        continue;
      }
      const PetscReal m_eff = m[p] + talus::coupling::added_mass(c_vm, 2 * r[p], rho_f);
      const Vec3 drag = m_eff * (v[p] - start[p]) / h - f_pres[p] - m[p] * g;
      gain += h * drag;
      const PetscReal phi = 1 - eps[p];
      const PetscReal c = implicit ? phi / eps[p] + (pressure ? phi / (eps[p] * eps[p]) : 0.0) : 0.0;
      const Vec3 u_eff = (u_f[p] + c * v_ref[p]) / (1 + c);
      const Vec3 v_mean = u_eff - drag / (beta[p] * (1 + c));
      share += h * beta[p] * c * (v_ref[p] - v_mean);
    }
  }
  ASSERT_EQ(s.exchange.exchange_fields(view, dt_f, s.source, s.coefficient, s.velocity_local), 0);
  if (implicit) {
    EXPECT_GT(share.norm(), 1e-6 * gain.norm());  // the term is really there
  }
  const Vec3 returned = gain - share;
  for (int c = 0; c < 3; ++c) {
    PetscScalar fluid;
    ASSERT_EQ(VecStrideSum(s.source, c, &fluid), 0);
    EXPECT_NEAR(-fluid * s.layout.cell_volume() * dt_f, returned[c], tolerance * gain.norm())
        << "component " << c;
  }
}

std::string combination_name(const ::testing::TestParamInfo<Combination> &info) {
  const std::string fluid_drag = std::get<3>(info.param);
  return std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param) + "_" +
         std::get<2>(info.param) + "_displacement" +
         (fluid_drag.empty() ? "" : "_" + fluid_drag + "_fluid_drag");
}

INSTANTIATE_TEST_SUITE_P(
    EveryCombination, CouplingBalance,
    ::testing::Combine(::testing::Values("pressure_gradient", "archimedes", "none"),
                       ::testing::Values("explicit", "implicit", "exponential"),
                       ::testing::Values("implicit", "explicit"), ::testing::Values("")),
    combination_name);

INSTANTIATE_TEST_SUITE_P(
    EveryFluidDrag, CouplingBalance,
    ::testing::Combine(::testing::Values("pressure_gradient", "archimedes"),
                       ::testing::Values("implicit", "exponential"),
                       ::testing::Values("implicit", "explicit"),
                       ::testing::Values("reaction", "reaction_local", "implicit",
                                         "reaction_iterated")),
    combination_name);

}  // namespace
