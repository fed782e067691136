// The owned spheres of a particle store as the momentum exchange sees them when bodies may be
// clumps (multi-sphere rigid bodies): one entry per owned sphere, in body order, with
//   mass         the body's mass shared by sphere volume, m_b V_i / sum_j V_j (sums to m_b);
//   volume share V_body / sum_j V_j with V_body = pi d^3 / 6 (d the body's volume-equivalent
//                diameter): the overlapping spheres of a clump count for the clump's own volume
//                in the fluid fraction, the buoyancy and the added mass (1 for single spheres
//                and for clumps of spheres that do not overlap);
//   flags        the body's;
//   body, body_position, motion: the sphere's body, the bodies' centres and their motion
//                records (dem::FluidStepMotion, in the store's rows), for the implicit
//                displacement's mean velocities;
// and their velocities v + omega x (x_i - x_b), what the drag law and the fluid see.
// Why per sphere, not per body: each sphere sits in its own cells; its drag is computed at its
// own fluid fraction and slip velocity and summed to the body by MomentumExchange::kick_bodies.
// What this is not: a shape-corrected drag. Each sphere's drag is the drag law's at its own
// diameter and the body gets the sum; where a clump's spheres overlap that exceeds the drag of
// the volume-equivalent sphere (Stokes: sum_i d_i / d_eq, 5.25 for cases/shapes/rounded.shape,
// whose nine spheres' volumes add up to 2.03 V_body). No published correction is applied.
// Only owned bodies' spheres enter (the store keeps every sphere of an owned body as owned,
// whichever subdomain it reaches into; ghost copies are for contacts only), so every fluid
// force is computed, applied and returned to the fluid exactly once.
// Covered by tests/unit/coupling_clump_test.cpp and tests/mpi/coupling_rank_test.cpp.
#pragma once
#include <span>
#include <vector>

#include "talus/coupling/exchange.hpp"
#include "talus/dem/particles.hpp"

namespace talus::coupling {

class BodySpheres {
 public:
  // Fills `view` with the store's owned spheres (spans into the store and into this object,
  // valid until the next call or a change of the store; the exchange writes the bodies'
  // motion records through it).
  PetscErrorCode view(dem::ParticleStore &store, SphereView *view);
  // v + omega x r of every owned sphere, from the bodies' present state.
  std::span<const Vec3> velocities(const dem::ParticleStore &store);

 private:
  std::vector<PetscReal> mass_, share_;
  std::vector<std::uint8_t> flags_;
  std::vector<Vec3> velocity_;
};

}  // namespace talus::coupling
