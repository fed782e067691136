// Halo: ghost copies of the spheres of other ranks (and of periodic images, this rank's own
// included) that lie within a cutoff of this rank's subdomain, with the rows of their bodies;
// and the reverse sum that brings the forces and torques accumulated on ghost bodies home to
// their owners.
//
// Cutoff. A sphere is a ghost on rank r if its centre, or its centre shifted by a period along
// periodic axes, is within `cutoff` (Euclidean distance) of r's box. halo_cutoff() gives
//   cutoff = 2 R_max + skin + kernel_width,
// R_max the largest bounding radius of any body (centre of mass to the farthest sphere
// surface). Why this suffices: between rebuilds every centre moves less than skin/2 (the
// neighbour-list rule), so a sphere of an owned body is within R_max + skin/2 of the box, and
// any sphere touching it was, at the rebuild, within R_max + r_max + skin <= 2 R_max + skin.
// The coupling kernel width (0 for pure DEM) widens it for the fluid smoothing. Straddling
// clumps: only their spheres within the cutoff are sent, each ghost body carries the range of
// its ghost spheres (first_sphere, sphere_count) on the receiving rank.
//
// Contact rule (who computes a contact between local and ghost spheres): computes_contact().
// Owned-owned pairs are computed here; an owned-ghost pair only by the rank that owns the body
// with the LOWER id; ghost-ghost pairs never. The computing rank adds the force and torque to
// both bodies' rows; the ghost's share goes to its owner with reverse_sum(). So every contact
// is computed once in the whole run and its force reaches each side exactly once, and the
// contact history lives with the lower-id body (body_attachment.hpp). A body never touches its
// own periodic image (equal ids).
//
// Use: after migrate(), build(); every DEM sub-step after the owners moved, update(); after
// the contact pass, reverse_sum(). Events DEMHalo (build, update) and DEMReverse.
// Covered by tests/mpi/parallel_halo_test.cpp.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "talus/dem/particles.hpp"
#include "talus/parallel/decomposition.hpp"
#include "talus/parallel/exchange.hpp"

namespace talus::parallel {

// Collective: 2 R_max + skin + kernel_width with R_max the global largest bounding radius.
PetscErrorCode halo_cutoff(MPI_Comm comm, const dem::ParticleStore &store, PetscReal skin,
                           PetscReal kernel_width, PetscReal *cutoff);

// Whether this rank computes the contact between spheres of bodies a and b (rows of Bodies).
inline bool computes_contact(PetscInt a, PetscInt b, PetscInt owned_bodies,
                             std::span<const std::int64_t> id) {
  const bool a_owned = a < owned_bodies, b_owned = b < owned_bodies;
  if (a_owned && b_owned) return a != b;
  if (!a_owned && !b_owned) return false;
  return a_owned ? id[a] < id[b] : id[b] < id[a];
}

struct HaloStats {
  PetscInt ghost_bodies = 0, ghost_spheres = 0;
  PetscInt64 build_bytes = 0;    // sent to other ranks by the last build()
  PetscInt64 update_bytes = 0;   // sent to other ranks by one update()
  PetscInt64 reverse_bytes = 0;  // sent to other ranks by one reverse_sum()
};

class Halo {
 public:
  // Collective. Clears the ghosts of `store` and appends the new ones.
  PetscErrorCode build(const Decomposition &decomposition, dem::ParticleStore &store,
                       PetscReal cutoff);
  // Collective. Refreshes ghost bodies (position, orientation, velocity, angular velocity) and
  // ghost sphere positions from their owners, keeping the pattern of the last build.
  PetscErrorCode update(dem::ParticleStore &store);
  // Collective. Adds the force and torque of every ghost body onto its owner's row.
  PetscErrorCode reverse_sum(dem::ParticleStore &store);

  const HaloStats &stats() const { return stats_; }
  // Periodic shift of ghost body g (counted from the first ghost), added to its owner's position.
  const Vec3 &ghost_shift(PetscInt g) const { return shift_[g]; }

 private:
  Exchange bodies_, spheres_;
  std::vector<Vec3> shift_;  // per ghost body
  // Owned body / sphere of each packed send slot, and the update buffers (reused).
  std::vector<PetscInt> body_slot_root_, sphere_slot_root_;
  std::vector<PetscReal> body_send_, body_recv_;
  std::vector<Vec3> sphere_send_, sphere_recv_;
  HaloStats stats_;
};

}  // namespace talus::parallel
