// Owned spheres of bodies that may be clumps, for the exchange: see
// include/talus/coupling/body_spheres.hpp. Covered by tests/unit/coupling_clump_test.cpp.
#include "talus/coupling/body_spheres.hpp"

namespace talus::coupling {

PetscErrorCode BodySpheres::view(dem::ParticleStore &store, SphereView *view) {
  PetscFunctionBeginUser;
  auto &b = store.bodies();
  const auto &s = store.spheres();
  const std::size_t n = store.owned_spheres();
  mass_.resize(n), share_.resize(n), flags_.resize(n);
  for (PetscInt i = 0; i < store.owned_bodies(); ++i) {
    const PetscInt first = b.first_sphere[i], count = b.sphere_count[i];
    PetscReal r3 = 0.0;  // sum of the spheres' r^3
    for (PetscInt p = first; p < first + count; ++p) r3 += s.radius[p] * s.radius[p] * s.radius[p];
    const PetscReal half_d = 0.5 * b.diameter[i];
    const PetscReal share = count == 1 ? 1.0 : half_d * half_d * half_d / r3;
    for (PetscInt p = first; p < first + count; ++p) {
      mass_[p] = count == 1 ? b.mass[i] : b.mass[i] * s.radius[p] * s.radius[p] * s.radius[p] / r3;
      share_[p] = share;
      flags_[p] = b.flags[i];
    }
  }
  *view = SphereView{std::span<const Vec3>(s.position.data(), n),
                     std::span<const PetscReal>(s.radius.data(), n),
                     mass_,
                     flags_,
                     std::span<dem::FluidStepMotion>(b.fluid_motion.data(), store.owned_bodies()),
                     std::span<const PetscInt>(s.body.data(), n),
                     std::span<const Vec3>(b.position.data(), store.owned_bodies()),
                     share_};
  PetscFunctionReturn(PETSC_SUCCESS);
}

std::span<const Vec3> BodySpheres::velocities(const dem::ParticleStore &store) {
  const auto &b = store.bodies();
  const auto &s = store.spheres();
  velocity_.resize(store.owned_spheres());
  for (PetscInt i = 0; i < store.owned_bodies(); ++i)
    for (PetscInt p = b.first_sphere[i]; p < b.first_sphere[i] + b.sphere_count[i]; ++p)
      velocity_[p] = b.velocity[i] + b.angular_velocity[i].cross(s.position[p] - b.position[i]);
  return velocity_;
}

}  // namespace talus::coupling
