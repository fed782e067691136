// Rigid-body integration: a torque-free asymmetric top keeps |L| and its energy to 1e-6
// relative over 1e5 steps (the splitting scheme's energy error is bounded, O(dt^2)), spin about
// the intermediate axis is unstable (the tennis-racket flip) while spin about the largest and
// smallest axes is stable, and free flight under gravity is exact for velocity Verlet.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/dem/integrator.hpp"

using namespace talus::dem;

namespace {
double energy(const Quat &q, const Vec3 &L, const Vec3 &I) {
  const Vec3 Lb = q.conjugate() * L;
  return 0.5 * (Lb.array().square() / I.array()).sum();
}
// Body-frame angular momentum after `steps` of size dt, tracking the extremes of Lb[axis].
Vec3 spin(const Vec3 &I, Vec3 Lb0, double dt, int steps, double *min_axis, int axis,
          double *max_energy_error = nullptr, double *max_norm_error = nullptr) {
  Quat q = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  const Vec3 L = q * Lb0;
  const double e0 = energy(q, L, I);
  *min_axis = Lb0[axis];
  for (int s = 0; s < steps; ++s) {
    free_rotation(&q, L, I, dt);
    const Vec3 Lb = q.conjugate() * L;
    *min_axis = std::min(*min_axis, Lb[axis]);
    if (max_energy_error)
      *max_energy_error = std::max(*max_energy_error, std::abs(energy(q, L, I) - e0) / e0);
    if (max_norm_error)
      *max_norm_error = std::max(*max_norm_error, std::abs(Lb.norm() - L.norm()) / L.norm());
  }
  return q.conjugate() * L;
}
}  // namespace

TEST(DemIntegrator, AsymmetricTopKeepsAngularMomentumAndEnergy) {
  const Vec3 I(1.0, 2.0, 3.0);
  const Vec3 Lb0(1.0, 0.5, 2.0);  // |omega| ~ 1.2 rad/s: 1e5 steps of 1e-3 s = ~20 turns
  double min_axis, energy_error = 0, norm_error = 0;
  spin(I, Lb0, 1e-3, 100000, &min_axis, 0, &energy_error, &norm_error);
  EXPECT_LT(energy_error, 1e-6);
  EXPECT_LT(norm_error, 1e-6);
  // Halving dt divides the bounded energy error by ~4 (second order).
  double coarse = 0, fine = 0;
  spin(I, Lb0, 4e-3, 25000, &min_axis, 0, &coarse);
  spin(I, Lb0, 2e-3, 50000, &min_axis, 0, &fine);
  EXPECT_GT(coarse / fine, 3.5);
  EXPECT_LT(coarse / fine, 4.5);
}

TEST(DemIntegrator, IntermediateAxisIsUnstable) {
  const Vec3 I(1.0, 2.0, 3.0);
  double min_axis;
  // Spin about the intermediate axis (y) with a 1e-3 perturbation flips it over.
  spin(I, Vec3(1e-3, 1.0, 1e-3), 1e-3, 40000, &min_axis, 1);
  EXPECT_LT(min_axis, -0.9);
  // About the smallest and largest axes the same perturbation stays small.
  spin(I, Vec3(1.0, 1e-3, 1e-3), 1e-3, 40000, &min_axis, 0);
  EXPECT_GT(min_axis, 0.999);
  spin(I, Vec3(1e-3, 1e-3, 1.0), 1e-3, 40000, &min_axis, 2);
  EXPECT_GT(min_axis, 0.999);
}

TEST(DemIntegrator, FreeFlightUnderGravityIsExact) {
  ParticleStore store;
  NewBody nb;
  nb.diameter = 0.01;
  nb.density = 1000;
  nb.velocity = Vec3(1, 0, 2);
  ASSERT_EQ(store.add_body(nb), 0);
  const Vec3 g(0, 0, -9.81);
  const double dt = 1e-3;
  for (int s = 0; s < 1000; ++s) {
    kick(store, 0.5 * dt, g);
    drift(store, dt);
    kick(store, 0.5 * dt, g);
  }
  EXPECT_NEAR(store.bodies().position[0].z(), 2.0 - 0.5 * 9.81, 1e-10);
  EXPECT_NEAR(store.bodies().velocity[0].z(), 2.0 - 9.81, 1e-10);
}
