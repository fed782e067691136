// Clumps (multi-sphere rigid bodies) in the unresolved coupling: BodySpheres
// (include/talus/coupling/body_spheres.hpp) and MomentumExchange::kick_bodies
// (src/coupling/exchange_bodies.cpp), through the whole exchange path (fluid fraction, gather,
// pressure gradient, drag law, sub-stepping, source):
//  - settling: a dumbbell of two touching spheres of diameter d_s (body volume-equivalent
//    diameter d = 50 um, glass in water, Re_s ~ 0.06) released at rest in a quiescent liquid
//    (hydrostatic cell pressure, -V grad p buoyancy), axis horizontal and tilted by 35 degrees,
//    reaches the terminal velocity v that balances its buoyant weight with the sum of its two
//    spheres' Schiller-Naumann drags, 2 * 3 pi mu d_s (1 + 0.15 Re_s^0.687) v = (rho_p - rho_f)
//    V g, solved here by bisection (independent of drag/correlations.hpp): within 1e-6
//    (observed 2e-16), and stays torque-free (|omega| below 1e-12 rad/s: the clump is
//    symmetric about its centre);
//  - torque: an asymmetric clump (sphere radii 1 : 0.6, touching, axis vertical) at rest in the
//    shear flow u = (gamma z, 0, 0): after one kick of h = 1e-6 response times, dL/h and m dv/h
//    match sum_i r_i x F_i and sum_i F_i with F_i = 3 pi mu d_i (1 + 0.15 Re_i^0.687) u(z_i)
//    computed by hand, within 1e-5 (the drag's own O(h / tau) response);
//  - momentum balance: 40 bodies (spheres, dumbbells, asymmetric clumps; random orientation,
//    velocity, spin; every fourth frozen) in a random flow over 10 sub-steps: the fluid's
//    sum_c S_c V_c dt equals minus the particles' sum_b [m_eff dv - (sum_i F_pres,i + m g) dt]
//    (frozen bodies: their spheres' steady drag), 1e-12 relative, for every buoyancy and drag
//    integration (explicit displacement; with the implicit one see coupling_exchange_test.cpp);
//  - stiffness: the asymmetric clump settling (it turns and drifts sideways to a steady state)
//    with DEM steps of 100 translational response times stays stable with the exponential and
//    implicit integrations and reaches the steady state of steps of 0.5 tau (1e-6); the
//    explicit one is refused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "coupling_test_support.hpp"
#include "talus/coupling/body_spheres.hpp"

namespace {

using talus::coupling::BodySpheres;
using talus::coupling::SphereView;
using talus::coupling::Vec3;
using talus::dem::BodyTemplate;
using talus::dem::ParticleStore;
using talus::test::ExchangeScene;
using Quat = Eigen::Quaterniond;

constexpr PetscReal kRhoP = 2500, kRhoF = 1000, kMu = 1e-3, kG = 9.81;

// Two touching spheres of radii proportional to 1 and `ratio` on the z axis, scaled to unit
// volume-equivalent diameter, centre of mass at the origin; moments per unit density.
BodyTemplate two_spheres(PetscReal ratio) {
  const PetscReal k = std::cbrt(1.0 / (8.0 * (1.0 + ratio * ratio * ratio)));
  const PetscReal a[2] = {k, k * ratio};
  const PetscReal m[2] = {4.0 / 3.0 * PETSC_PI * a[0] * a[0] * a[0],
                          4.0 / 3.0 * PETSC_PI * a[1] * a[1] * a[1]};
  const PetscReal z_com = m[1] * (a[0] + a[1]) / (m[0] + m[1]);
  BodyTemplate t;
  t.name = ratio == 1.0 ? "dumbbell" : "asymmetric";
  t.sphere_offsets = {Vec3(0, 0, -z_com), Vec3(0, 0, a[0] + a[1] - z_com)};
  t.sphere_radii = {a[0], a[1]};
  t.unit_volume = PETSC_PI / 6.0;
  PetscReal axial = 0, transverse = 0;
  for (int i = 0; i < 2; ++i) {
    axial += 0.4 * m[i] * a[i] * a[i];
    transverse += 0.4 * m[i] * a[i] * a[i] + m[i] * t.sphere_offsets[i].squaredNorm();
  }
  t.unit_principal_moments = Vec3(transverse, transverse, axial);
  return t;
}

// Schiller-Naumann drag coefficient F / slip of a sphere, by hand (centrifuge paper eq. 21).
PetscReal schiller_naumann_beta(PetscReal d, PetscReal slip) {
  const PetscReal re = kRhoF * slip * d / kMu;
  return 3 * PETSC_PI * kMu * d * (1 + 0.15 * std::pow(re, 0.687));
}

struct Clump {
  ParticleStore store;
  BodySpheres spheres;
  SphereView view;
  explicit Clump(const BodyTemplate &t, PetscReal d, const Vec3 &x, const Quat &q) {
    talus::dem::NewBody b;
    b.id = 7;
    b.template_index = store.add_template(t);
    b.diameter = d;
    b.density = kRhoP;
    b.position = x;
    b.orientation = q;
    EXPECT_EQ(store.add_body(b), 0);
    EXPECT_EQ(spheres.view(store, &view), 0);
  }
  auto &body() { return store.bodies(); }
};

struct Settled {
  Vec3 v, omega;
};

// The clump held in place (the liquid is uniform) released at rest, for `steps` fluid steps of
// 5 kicks of h = h_over_tau m / beta_Stokes.
Settled settle(const BodyTemplate &t, const Quat &q, PetscReal h_over_tau, const char *scheme,
               int steps = 400) {
  const PetscReal d = 50e-6, cell = 200e-6;
  std::string opts = "-drag_model schiller_naumann -coupling_drag_integration ";
  opts += scheme;
  ExchangeScene s({6, 6, 12}, {6 * cell, 6 * cell, 12 * cell}, {false, false, false},
                  opts.c_str());
  s.hydrostatic(kRhoF, kG);
  s.to_local();
  Clump c(t, d, Vec3(3.1 * cell, 2.9 * cell, 6.3 * cell), q);
  EXPECT_EQ(s.exchange.update_fluid_fraction(c.view, s.eps), 0);
  PetscReal beta = 0;
  for (PetscReal r : c.view.radius) beta += 3 * PETSC_PI * kMu * 2 * r;
  const PetscReal h = h_over_tau * c.body().mass[0] / beta;
  for (int step = 0; step < steps; ++step) {
    if (s.exchange.sample_fluid(c.view, c.spheres.velocities(c.store), s.velocity_local,
                                s.pressure_local, kRhoF, kMu))
      return {Vec3::Constant(NAN), Vec3::Constant(NAN)};
    for (int n = 0; n < 5; ++n)
      if (s.exchange.kick_bodies(c.view, c.body(), 1, h, Vec3(0, 0, -kG)))
        return {Vec3::Constant(NAN), Vec3::Constant(NAN)};
    EXPECT_EQ(s.exchange.exchange_fields(c.view, 5 * h, s.source, s.coefficient), 0);
  }
  return {c.body().velocity[0], c.body().angular_velocity[0]};
}

TEST(CouplingClump, DumbbellSettlesAtTheSumOfItsSpheresDrag) {
  const BodyTemplate t = two_spheres(1.0);
  const PetscReal d = 50e-6, d_s = 2 * t.sphere_radii[0] * d;
  const PetscReal weight = (kRhoP - kRhoF) * PETSC_PI * d * d * d / 6 * kG;
  PetscReal lo = 0, hi = 1;  // bisection for 2 beta(v) v = weight
  for (int it = 0; it < 200; ++it) {
    const PetscReal v = 0.5 * (lo + hi);
    (2 * schiller_naumann_beta(d_s, v) * v > weight ? hi : lo) = v;
  }
  const PetscReal reference = 0.5 * (lo + hi);
  const Quat horizontal(Eigen::AngleAxisd(0.5 * PETSC_PI, Vec3::UnitY()));
  const Quat tilted(Eigen::AngleAxisd(35.0 / 180 * PETSC_PI, Vec3(1, 2, 0).normalized()));
  for (const Quat &q : {horizontal, tilted}) {
    const Settled r = settle(t, q, 2.0, "exponential");
    EXPECT_NEAR(-r.v.z(), reference, 1e-6 * reference);
    EXPECT_NEAR(r.v.x(), 0.0, 1e-9 * reference);
    EXPECT_NEAR(r.v.y(), 0.0, 1e-9 * reference);
    EXPECT_LT(r.omega.norm(), 1e-12);
    std::printf("dumbbell d_s = %g m, Re_s = %.3g: terminal %.9g m/s, by hand %.9g m/s, relative "
                "error %.1e, |omega| %.1e rad/s\n",
                d_s, kRhoF * reference * d_s / kMu, -r.v.z(), reference,
                std::abs(-r.v.z() / reference - 1), r.omega.norm());
  }
}

TEST(CouplingClump, AsymmetricClumpInShearFeelsTheSummedTorque) {
  const PetscReal d = 0.5e-3, cell = 2e-3, gamma = 20.0;
  ExchangeScene s({6, 6, 12}, {6 * cell, 6 * cell, 12 * cell}, {true, true, false},
                  "-drag_model schiller_naumann -coupling_buoyancy none");
  PetscScalar ****u;
  DMDAVecGetArrayDOF(s.exchange.vector_dm(), s.velocity, &u);
  for (PetscInt k = 0; k < 12; ++k)
    for (PetscInt j = 0; j < 6; ++j)
      for (PetscInt i = 0; i < 6; ++i) u[k][j][i][0] = gamma * s.layout.centre(2, k);
  DMDAVecRestoreArrayDOF(s.exchange.vector_dm(), s.velocity, &u);
  s.to_local();
  Clump c(two_spheres(0.6), d, Vec3(3.1 * cell, 2.9 * cell, 6.3 * cell), Quat::Identity());
  ASSERT_EQ(s.exchange.update_fluid_fraction(c.view, s.eps), 0);
  ASSERT_EQ(s.exchange.sample_fluid(c.view, c.spheres.velocities(c.store), s.velocity_local,
                                    s.pressure_local, kRhoF, kMu),
            0);
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  PetscReal beta = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const Vec3 &x = c.view.position[i];
    const Vec3 u_i(gamma * x.z(), 0, 0);
    const Vec3 f = schiller_naumann_beta(2 * c.view.radius[i], u_i.norm()) * u_i;
    force += f;
    torque += (x - c.body().position[0]).cross(f);
    beta += f.norm() / u_i.norm();
  }
  const PetscReal h = 1e-6 * c.body().mass[0] / beta;
  ASSERT_EQ(s.exchange.kick_bodies(c.view, c.body(), 1, h, Vec3::Zero()), 0);
  const Vec3 got_force = c.body().mass[0] * c.body().velocity[0] / h;
  const Vec3 got_torque = c.body().angular_momentum[0] / h;
  EXPECT_GT(std::abs(torque.y()), 1e-3 * force.norm() * d);
  EXPECT_LT((got_force - force).norm(), 1e-5 * force.norm());
  EXPECT_LT((got_torque - torque).norm(), 1e-5 * torque.norm());
  std::printf("shear: torque %.9g N m (by hand %.9g), force %.9g N (by hand %.9g)\n",
              got_torque.y(), torque.y(), got_force.x(), force.x());
}

void check_balance(const char *options) {
  ExchangeScene s({10, 8, 6}, {0.10, 0.08, 0.06}, {true, false, false}, options);
  const PetscReal rho_f = 1400, mu = 0.84, dt_f = 1e-3;
  const Vec3 g(0, 0, -9.81);
  std::mt19937 rng(9);
  std::uniform_real_distribution<PetscReal> u(0.0, 1.0);
  ParticleStore store;
  const std::int32_t templates[3] = {0, store.add_template(two_spheres(1.0)),
                                     store.add_template(two_spheres(0.6))};
  for (int b = 0; b < 40; ++b) {
    talus::dem::NewBody nb;
    nb.id = b;
    nb.template_index = templates[b % 3];
    nb.flags = b % 4 == 0 ? talus::dem::kFrozen : 0;
    nb.diameter = 0.002 + 0.004 * u(rng);
    nb.density = 2500;
    nb.position = Vec3(0.01 + 0.08 * u(rng), 0.01 + 0.06 * u(rng), 0.01 + 0.04 * u(rng));
    nb.orientation = Quat(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    nb.velocity = 0.05 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    nb.angular_velocity = 20.0 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    ASSERT_EQ(store.add_body(nb), 0);
  }
  BodySpheres spheres;
  SphereView view;
  ASSERT_EQ(spheres.view(store, &view), 0);
  ASSERT_EQ(VecSetRandom(s.velocity, nullptr), 0);
  ASSERT_EQ(VecScale(s.velocity, 0.1), 0);
  s.hydrostatic(rho_f, 9.81);
  s.to_local();
  auto &b = store.bodies();
  const std::vector<Vec3> v0(b.velocity.begin(), b.velocity.end());
  ASSERT_EQ(s.exchange.update_fluid_fraction(view, s.eps), 0);
  ASSERT_EQ(s.exchange.sample_fluid(view, spheres.velocities(store), s.velocity_local,
                                    s.pressure_local, rho_f, mu),
            0);
  const std::vector<Vec3> v_sphere(spheres.velocities(store).begin(),
                                   spheres.velocities(store).end());
  for (int n = 0; n < 10; ++n)
    ASSERT_EQ(s.exchange.kick_bodies(view, b, store.owned_bodies(), dt_f / 10, g), 0);
  const auto f_pres = s.exchange.pressure_force();
  const auto beta = s.exchange.beta();
  const auto u_f = s.exchange.fluid_velocity_at_spheres();
  const PetscReal c_vm = s.exchange.forces().virtual_mass_coefficient;
  Vec3 particles = Vec3::Zero();
  for (PetscInt i = 0; i < store.owned_bodies(); ++i) {
    const PetscInt first = b.first_sphere[i], last = first + b.sphere_count[i];
    if (b.flags[i] & talus::dem::kFrozen) {
      EXPECT_EQ(b.velocity[i], v0[i]);
      for (PetscInt p = first; p < last; ++p) particles += beta[p] * (u_f[p] - v_sphere[p]) * dt_f;
      continue;
    }
    PetscReal m_eff = b.mass[i];
    Vec3 other = b.mass[i] * g;
    for (PetscInt p = first; p < last; ++p) {
      m_eff += view.share(p) * talus::coupling::added_mass(c_vm, 2 * view.radius[p], rho_f);
      other += f_pres[p];
    }
    particles += m_eff * (b.velocity[i] - v0[i]) - other * dt_f;
  }
  ASSERT_EQ(s.exchange.exchange_fields(view, dt_f, s.source, s.coefficient), 0);
  const PetscReal scale = particles.norm();
  EXPECT_GT(scale, 0.0);
  for (int c = 0; c < 3; ++c) {
    PetscScalar fluid;
    ASSERT_EQ(VecStrideSum(s.source, c, &fluid), 0);
    EXPECT_NEAR(fluid * s.layout.cell_volume() * dt_f, -particles[c], 1e-12 * scale)
        << "component " << c << " " << options;
  }
}

TEST(CouplingClump, MomentumBalancesToRoundOff) {
  for (const char *buoyancy : {"pressure_gradient", "archimedes", "none"})
    for (const char *scheme : {"explicit", "implicit", "exponential"}) {
      std::string opts = "-drag_model di_felice -coupling_displacement explicit -coupling_buoyancy ";
      opts += std::string(buoyancy) + " -coupling_drag_integration " + scheme;
      // The explicit scheme needs h below 2 tau: a viscous liquid (tau ~ 10 ms) and 0.1 ms.
      check_balance(opts.c_str());
      check_balance((opts + " -coupling_virtual_mass_coefficient 0.5 "
                            "-coupling_void_fraction_assignment linear")
                        .c_str());
    }
}

TEST(CouplingClump, StiffClumpIsStableAndReachesTheSteadyState) {
  const BodyTemplate t = two_spheres(0.6);
  const Quat q(Eigen::AngleAxisd(0.6, Vec3(1, 1, 0).normalized()));
  const Settled fine = settle(t, q, 0.5, "exponential", 2000);
  ASSERT_GT(fine.omega.norm() + std::abs(fine.v.x()), 0.0);
  for (const char *scheme : {"exponential", "implicit"}) {
    const Settled stiff = settle(t, q, 100.0, scheme, 100);
    EXPECT_LT((stiff.v - fine.v).norm(), 1e-6 * fine.v.norm()) << scheme;
    EXPECT_LT((stiff.omega - fine.omega).norm(), 1e-6 * fine.omega.norm() + 1e-9) << scheme;
    std::printf("%s at h = 100 tau: v = (%.6g, %.6g, %.6g) m/s, omega = (%.3g, %.3g, %.3g) rad/s\n",
                scheme, stiff.v.x(), stiff.v.y(), stiff.v.z(), stiff.omega.x(), stiff.omega.y(),
                stiff.omega.z());
  }
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  EXPECT_TRUE(std::isnan(settle(t, q, 100.0, "explicit", 1).v.x()));
  PetscPopErrorHandler();
}

}  // namespace
